#!/usr/bin/env bash
# Fill wheelhouse/ (git-ignored) with what the image installs, so that the
# image build needs no network: every wheel pinned by requirements.lock, each
# checked against the lock's sha256, plus this project's own wheel.
#
#   scripts/wheelhouse.sh && buildah build --isolation chroot --format docker -t unsteady-frames .
#
# Wheels are for CPython 3.11 (the image's interpreter) on this machine's
# platform.  pip's cache makes a second run quick.
set -euo pipefail
cd "$(dirname "$0")/.."
out=wheelhouse
python="${PYTHON:-python3}"

rm -rf "$out"
mkdir -p "$out"
# Only the registry: no local find-links or constraints of this machine's
# pip configuration, which could offer files the lock does not list.
env -u PIP_FIND_LINKS -u PIP_CONSTRAINT PIP_CONFIG_FILE=/dev/null \
    "$python" -m pip download --quiet --disable-pip-version-check \
    --require-hashes --no-deps --only-binary=:all: \
    --python-version 3.11 --implementation cp --abi cp311 --abi abi3 --abi none \
    --dest "$out" --requirement requirements.lock
"$python" -m pip wheel --quiet --disable-pip-version-check --no-deps --wheel-dir "$out" .
echo "wheelhouse/: $(find "$out" -name '*.whl' | wc -l) wheels, $(du -sh "$out" | cut -f1)"
