#!/usr/bin/env bash
# Build the image with buildah, run it, and check it from the host over a real
# socket: /healthz, /readyz, the report's example, /docs, and the image's own
# HEALTHCHECK on a server started with --port (called by .ci/run).
#
#   scripts/container_check.sh                  # base: python:3.11-slim, else a local Debian one
#   BASE_IMAGE=debian-python:latest scripts/container_check.sh
#   PORT=18300 scripts/container_check.sh       # a fixed port instead of a free one
#
# The build runs in a network namespace of its own with no network at all
# (unshare --net): the image installs wheelhouse/ from the hashed lock file.
# Needs root (buildah, unshare).  Once the base is cached: about 2 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."

python="${PYTHON:-python3}"
image="localhost/unsteady-frames:check-$$"
export BUILDAH_ISOLATION=chroot   # these machines cannot run an OCI runtime (crun)

log() { printf '== container: %s\n' "$*"; }

if ! command -v buildah >/dev/null 2>&1; then
    log "installing buildah from Debian's packages"
    apt-get install -y -q -o DPkg::Lock::Timeout=600 buildah \
        || { apt-get update -q && apt-get install -y -q -o DPkg::Lock::Timeout=600 buildah; }
fi

base="$(scripts/container_base.sh "${BASE_IMAGE:-python:3.11-slim}")"
log "base image $base"

scripts/wheelhouse.sh
log "building $image with no network"
started=$SECONDS
unshare --net buildah build --quiet --isolation chroot --format docker \
    --build-arg BASE_IMAGE="$base" --tag "$image" . >/dev/null
trap 'buildah rmi "$image" >/dev/null 2>&1 || true' EXIT
log "built in $((SECONDS - started)) s, $(buildah images --format '{{.Size}}' "$image")"

# The image's own HEALTHCHECK command, run as Docker would run it.
healthcheck="$(buildah inspect --type image --format '{{.Docker.Config.Healthcheck.Test}}' "$image")"
log "HEALTHCHECK $healthcheck"
read -r -a healthcheck <<<"${healthcheck//[\[\]]/}"
[ "${healthcheck[0]:-}" = CMD ] || { echo "no exec-form HEALTHCHECK in the image" >&2; exit 1; }
healthcheck=("${healthcheck[@]:1}")

port="${PORT:-$("$python" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}"
server_log="$(mktemp)"
container="$(buildah from --quiet "$image")"
server=""
cleanup() {
    if [ -n "$server" ]; then kill -TERM -- "-$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
    buildah rm "$container" >/dev/null 2>&1 || true
    buildah rmi "$image" >/dev/null 2>&1 || true
    rm -f "$server_log"
}
trap cleanup EXIT

# The host's network (chroot isolation), on loopback only.  The image sets
# UNSTEADY_FRAMES_PORT=8000: the flag must win, and the health check follow it.
log "running the image: unsteady-frames --host 127.0.0.1 --port $port"
setsid buildah run "$container" -- unsteady-frames --host 127.0.0.1 --port "$port" \
    >"$server_log" 2>&1 &
server=$!

if ! "$python" scripts/container_probe.py "http://127.0.0.1:$port"; then
    echo "--- server log" >&2
    cat "$server_log" >&2
    exit 1
fi
buildah run "$container" -- "${healthcheck[@]}"
log "HEALTHCHECK healthy on port $port"

kill -TERM -- "-$server"
wait "$server" 2>/dev/null || true
server=""
if buildah run "$container" -- "${healthcheck[@]}" 2>/dev/null; then
    echo "HEALTHCHECK still healthy after the server stopped" >&2
    exit 1
fi
log "HEALTHCHECK unhealthy once the server stopped"
log "ok"
