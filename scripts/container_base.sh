#!/usr/bin/env bash
# Print the name of a base image for the Dockerfile, making one if need be.
#
#   scripts/container_base.sh [IMAGE]     (IMAGE defaults to python:3.11-slim)
#
# 1. IMAGE if buildah already has it, or can pull it from a registry.
# 2. Otherwise (no registry reachable, as on an air-gapped machine) a Debian
#    bookworm base built with debootstrap from Debian's packages: python3
#    (CPython 3.11, the lock's interpreter) and python3-venv.  It is cached
#    as a buildah image and as a tarball under $CACHE_DIR, so only the first
#    run on a machine pays for debootstrap (about 2 min).
# Progress goes to stderr; only the image name goes to stdout.
set -euo pipefail

image="${1:-python:3.11-slim}"
cache_dir="${CACHE_DIR:-/var/cache/unsteady-frames}"
suite="${DEBIAN_SUITE:-bookworm}"
mirror="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
packages="python3,python3-venv"
# The tag names what the base holds, so a change of suite or packages makes a new one.
tag="$suite-$(printf '%s %s' "$suite" "$packages" | sha256sum | cut -c1-12)"
local_base="localhost/unsteady-frames-base:$tag"
tarball="$cache_dir/base-$tag.tar"

log() { printf 'container_base: %s\n' "$*" >&2; }

if buildah inspect --type image "$image" >/dev/null 2>&1; then
    log "using $image (already present)"
    echo "$image"
    exit 0
fi
if timeout 120 buildah pull --quiet --retry 1 "$image" >/dev/null 2>&1; then
    log "pulled $image"
    echo "$image"
    exit 0
fi
log "$image cannot be pulled (no registry reachable?); using a local Debian base"

if buildah inspect --type image "$local_base" >/dev/null 2>&1; then
    log "using cached $local_base"
    echo "$local_base"
    exit 0
fi

mkdir -p "$cache_dir"
if [ ! -s "$tarball" ]; then
    command -v debootstrap >/dev/null || {
        log "installing debootstrap from Debian's packages"
        apt-get install -y -q -o DPkg::Lock::Timeout=600 debootstrap >&2 \
            || { apt-get update -q >&2 && apt-get install -y -q -o DPkg::Lock::Timeout=600 debootstrap >&2; }
    }
    root="$(mktemp -d "$cache_dir/rootfs.XXXXXX")"
    trap 'rm -rf "$root"' EXIT
    log "debootstrap $suite ($packages) from $mirror into $root"
    debootstrap --variant=minbase --include="$packages" "$suite" "$root" "$mirror" >&2
    # Nothing of the package manager's caches belongs in an image.
    rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin \
        "$root"/var/cache/apt/archives/*.deb "$root"/var/log/*.log
    tar -C "$root" --numeric-owner -cf "$tarball.partial.$$" .
    mv "$tarball.partial.$$" "$tarball"
    rm -rf "$root"
    trap - EXIT
fi

log "importing $tarball as $local_base"
container="$(buildah from scratch)"
trap 'buildah rm "$container" >/dev/null 2>&1 || true' EXIT
buildah add --quiet "$container" "$tarball" / >/dev/null
buildah config \
    --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --env LANG=C.UTF-8 \
    --cmd /bin/bash \
    --label "org.opencontainers.image.description=Debian $suite minbase with $packages (debootstrap)" \
    "$container"
buildah commit --quiet --rm "$container" "$local_base" >/dev/null
trap - EXIT
echo "$local_base"
