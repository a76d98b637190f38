#!/usr/bin/env bash
# A client generated from openapi/openapi.json, installed and used against a live server.
#
# In a temporary folder: a virtual environment with openapi-python-client
# (pinned below), the client it generates from the committed document
# (--fail-on-warning: nothing of the document may be dropped), installed
# there; then `unsteady-frames` (from the calling environment) on a free
# loopback port, and scripts/generated_client_check.py calls it through the
# client: a JSON analysis, an upload, a typed problem, CSV and figure bytes.
#
#   bash scripts/ci_generated_client.sh     # as in .ci/run, the project installed
set -euo pipefail
cd "$(dirname "$0")/.."

generator_version="0.29.1"
work="$(mktemp -d)"
log="$work/server.log"
server=""
cleanup() {
    if [ -n "$server" ]; then
        kill "$server" 2>/dev/null || true
        wait "$server" 2>/dev/null || true
    fi
    rm -rf "$work"
}
trap cleanup EXIT

python -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet --upgrade pip
"$work/venv/bin/python" -m pip install --quiet "openapi-python-client==${generator_version}"
(
    cd "$work"
    "$work/venv/bin/openapi-python-client" generate \
        --path "$OLDPWD/openapi/openapi.json" \
        --config "$OLDPWD/scripts/openapi-python-client.yaml" \
        --output-path "$work/client" \
        --meta setup \
        --fail-on-warning
)
"$work/venv/bin/python" -m pip install --quiet "$work/client"

port="$(python -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
base="http://127.0.0.1:${port}"
UNSTEADY_FRAMES_ACCESS_LOG=false UNSTEADY_FRAMES_LOG_LEVEL=warning \
    unsteady-frames --host 127.0.0.1 --port "$port" >"$log" 2>&1 &
server=$!
for _ in $(seq 1 120); do
    if python -c "import urllib.request; urllib.request.urlopen('${base}/readyz', timeout=1)" 2>/dev/null; then
        break
    fi
    if ! kill -0 "$server" 2>/dev/null; then
        cat "$log" >&2
        echo "the server exited before it was ready" >&2
        exit 1
    fi
    sleep 0.5
done

"$work/venv/bin/python" scripts/generated_client_check.py "$base" examples/mav_data.txt
