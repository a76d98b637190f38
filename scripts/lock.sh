#!/usr/bin/env bash
# Regenerate requirements.lock: the runtime dependencies of pyproject.toml
# (not the test extra) for the container image's interpreter (CPython 3.11 on
# Linux), every version pinned, every file's sha256 listed.
# The container image installs exactly this (scripts/wheelhouse.sh, Dockerfile);
# tests/project/test_lock.py fails, naming this script, when the lock misses a
# dependency of pyproject.toml.
#
#   scripts/lock.sh            # after any change to [project] dependencies
#   scripts/lock.sh --upgrade  # newest versions allowed by pyproject.toml
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v uv >/dev/null 2>&1; then
    python3 -m pip install --quiet uv
fi

uv pip compile pyproject.toml \
    --python-version 3.11 \
    --python-platform linux \
    --generate-hashes \
    --no-emit-package setuptools \
    --custom-compile-command "scripts/lock.sh" \
    --output-file requirements.lock \
    --quiet \
    "$@"
echo "wrote requirements.lock ($(grep -c '==' requirements.lock) pinned packages)"
