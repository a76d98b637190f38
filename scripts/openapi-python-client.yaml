# openapi-python-client settings of scripts/ci_generated_client.sh.
#
# The generator reads binary bodies only as application/octet-stream: the
# figures' image/png and image/svg+xml (and the analysis's text/csv) are
# generated as such, so a figure's response is a File with its bytes.
content_type_overrides:
  image/png: application/octet-stream
  image/svg+xml: application/octet-stream
  text/csv: application/octet-stream
post_hooks: []
