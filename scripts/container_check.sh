#!/usr/bin/env bash
# Build the image with buildah, run it, and check it from the host over a real
# socket: /healthz, /readyz, the report's example, /docs, and the image's own
# HEALTHCHECK on a server started with --port (called by .ci/run).  It runs the
# image twice: as is, and as the deployments run it (deploy/: read-only root
# file system, a fresh empty /tmp), the numba cache then seeded from the image.
#
# Start to ready (container started -> /readyz 200) is printed for each run
# beside issue 12's target of 5 s, and must stay within READY_WITHIN_S seconds
# (default 10: this shared machine's load alone can double it).  What makes the
# start fast is checked exactly: the server's log must say that it compiled no
# kernel ("kernels: numba, 0 compiled"), every one loaded from the numba cache
# warmed at build time.
#
#   scripts/container_check.sh                  # base: python:3.11-slim, else a local Debian one
#   BASE_IMAGE=debian-python:latest scripts/container_check.sh
#   PORT=18300 scripts/container_check.sh       # a fixed port instead of a free one
#   READY_WITHIN_S=5 scripts/container_check.sh   # fail past the target itself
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
fresh_tmp="$(mktemp -d)"
chmod 1777 "$fresh_tmp"
container="$(buildah from --quiet "$image")"
server=""
stop_server() {
    if [ -n "$server" ]; then kill -TERM -- "-$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; fi
    server=""
}
cleanup() {
    stop_server
    buildah umount "$container" >/dev/null 2>&1 || true
    buildah rm "$container" >/dev/null 2>&1 || true
    buildah rmi "$image" >/dev/null 2>&1 || true
    rm -rf "$server_log" "$fresh_tmp"
}
trap cleanup EXIT

# run_and_probe DESCRIPTION [buildah run options...]: start the server in the
# container on loopback (the host's network, chroot isolation), probe it, and
# print the server's own start-up line.  The image sets UNSTEADY_FRAMES_PORT=8000:
# the flag must win, and the health check follow it.
run_and_probe() {
    local description=$1
    shift
    log "running the image ($description): unsteady-frames --host 127.0.0.1 --port $port"
    STARTED_AT="$(date +%s.%N)"
    export STARTED_AT
    setsid buildah run "$@" "$container" -- unsteady-frames --host 127.0.0.1 --port "$port" \
        >"$server_log" 2>&1 &
    server=$!
    if ! "$python" scripts/container_probe.py "http://127.0.0.1:$port"; then
        echo "--- server log" >&2
        cat "$server_log" >&2
        exit 1
    fi
    grep -h "ready .* after the process started" "$server_log" | sed 's/^/  server: /' || true
    if ! grep -q "(kernels: numba, 0 compiled)" "$server_log"; then
        echo "--- server log" >&2
        cat "$server_log" >&2
        echo "the server compiled kernels at start: the image's numba cache was not used" >&2
        exit 1
    fi
}

# As the deployments run it: the root file system read-only where it matters
# (the seed and the venv, bind-mounted read-only from the container's own root)
# and an empty /tmp, where NUMBA_CACHE_DIR lies.
root="$(buildah mount "$container")"
run_and_probe "read-only, fresh /tmp" \
    --volume "$fresh_tmp:/tmp" \
    --volume "$root/home/app:/home/app:ro" --volume "$root/opt/venv:/opt/venv:ro"
if [ -z "$(ls -A "$fresh_tmp/unsteady-frames/numba" 2>/dev/null)" ]; then
    echo "the numba cache was not seeded into the fresh /tmp" >&2
    exit 1
fi
stop_server

run_and_probe "as built"
buildah run "$container" -- "${healthcheck[@]}"
log "HEALTHCHECK healthy on port $port"

stop_server
if buildah run "$container" -- "${healthcheck[@]}" 2>/dev/null; then
    echo "HEALTHCHECK still healthy after the server stopped" >&2
    exit 1
fi
log "HEALTHCHECK unhealthy once the server stopped"
log "ok"
