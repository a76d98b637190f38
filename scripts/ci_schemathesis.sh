#!/usr/bin/env bash
# Property-based API testing: schemathesis, every check, against a real server.
#
# Starts `unsteady-frames` on a free loopback port with small limits (so that
# every generated request is cheap; the served OpenAPI document shows those
# limits, so the schema and the server agree), waits for /readyz, runs
# schemathesis from the live /openapi.json for at most SCHEMATHESIS_MAX_TIME
# seconds, and stops the server.  Passing means: no server error, no schema
# violation, no failed check.  One worker: with two threads, hypothesis's
# lambda descriptions (ast.parse in both at once) can raise "SystemError: AST
# constructor recursion depth mismatch" on Python 3.11 (CPython gh-106905),
# a runtime error of schemathesis's own that fails the run.
#
#   bash scripts/ci_schemathesis.sh            # as in .ci/run
#   SCHEMATHESIS_SEED=7 bash scripts/ci_schemathesis.sh
set -euo pipefail
cd "$(dirname "$0")/.."

max_time="${SCHEMATHESIS_MAX_TIME:-150}"
max_examples="${SCHEMATHESIS_MAX_EXAMPLES:-60}"
seed="${SCHEMATHESIS_SEED:-20161}"
port="$(python -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
base="http://127.0.0.1:${port}"
log="$(mktemp)"
report="$(mktemp -d)"

UNSTEADY_FRAMES_MAX_SAMPLES=500 \
UNSTEADY_FRAMES_MAX_DATA_ROWS=500 \
UNSTEADY_FRAMES_MAX_EXPRESSION_LENGTH=120 \
UNSTEADY_FRAMES_ACCESS_LOG=false \
UNSTEADY_FRAMES_LOG_LEVEL=warning \
    unsteady-frames --host 127.0.0.1 --port "$port" >"$log" 2>&1 &
server=$!
cleanup() {
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
    rm -rf "$report"
}
trap cleanup EXIT

for _ in $(seq 1 120); do
    if python -c "import urllib.request, sys; urllib.request.urlopen('${base}/readyz', timeout=1)" 2>/dev/null; then
        break
    fi
    if ! kill -0 "$server" 2>/dev/null; then
        cat "$log"
        echo "the server exited before it was ready" >&2
        exit 1
    fi
    sleep 0.5
done

status=0
schemathesis --config-file scripts/schemathesis.toml run "${base}/openapi.json" \
    --checks all \
    --max-time "$max_time" \
    --max-examples "$max_examples" \
    --seed "$seed" \
    --request-timeout 20 \
    --workers 1 \
    --generation-database none \
    --no-color \
    --report ndjson --report-dir "$report" || status=$?

if grep -q "Traceback" "$log"; then
    echo "== the server logged a traceback:" >&2
    cat "$log" >&2
    status=1
fi
exit "$status"
