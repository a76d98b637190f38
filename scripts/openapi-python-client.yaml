# openapi-python-client settings of scripts/ci_generated_client.sh.
#
# The generated package is unsteady_frames_openapi_client: the name the
# generator would derive from the title, unsteady_frames_client, is the
# project's own hand-written client (client/).
#
# The generator reads binary bodies only as application/octet-stream: the
# figures' image/png and image/svg+xml (and the analysis's text/csv) are
# generated as such, so a figure's response is a File with its bytes.
content_type_overrides:
  image/png: application/octet-stream
  image/svg+xml: application/octet-stream
  text/csv: application/octet-stream
project_name_override: unsteady-frames-openapi-client
package_name_override: unsteady_frames_openapi_client
post_hooks: []
