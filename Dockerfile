# Unsteady Frames service. The build needs no network: it installs wheelhouse/,
# made on the host from the hashed lock file (README, "Docker"):
#   scripts/wheelhouse.sh
#   docker build -t unsteady-frames .     (or: buildah build --isolation chroot --format docker ...)
#   docker run --rm -p 8000:8000 unsteady-frames
# BASE_IMAGE: any image with CPython 3.11 as python3 and its venv module:
# python:3.11-slim, or Debian bookworm with python3-venv (scripts/container_base.sh).
ARG BASE_IMAGE=python:3.11-slim
FROM ${BASE_IMAGE}

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PATH=/opt/venv/bin:$PATH \
    MPLCONFIGDIR=/tmp/matplotlib \
    UNSTEADY_FRAMES_HOST=0.0.0.0 \
    UNSTEADY_FRAMES_PORT=8000 \
    UNSTEADY_FRAMES_PORT_FILE=/tmp/unsteady-frames.port

RUN groupadd --gid 10001 app && useradd --no-log-init --create-home --uid 10001 --gid 10001 app

# A virtual environment, not the system interpreter: a Debian python3 is
# marked externally managed (PEP 668) and its pip would refuse to install.
# Offline (--no-index), exactly the lock's versions, every file's hash checked.
RUN --mount=type=bind,source=.,target=/context \
    python3 -m venv /opt/venv \
    && pip install --no-cache-dir --no-index --find-links /context/wheelhouse \
        --require-hashes --only-binary=:all: --requirement /context/requirements.lock \
    && pip install --no-cache-dir --no-index --no-deps /context/wheelhouse/unsteady_frames-*.whl \
    && pip check

USER 10001:10001
WORKDIR /home/app
EXPOSE 8000

# The numba kernels and the report example's expression loops, compiled once here
# into numba's disk cache, at the path it has at run time (numba keys the loops'
# entries by their folder).  The cache must be writable, and the deployments'
# root file system is read-only with a fresh /tmp (deploy/): the image keeps the
# warm cache as a seed, copied into the cache folder when the command starts
# (src/unsteady_frames/service/ops/startup.py, 1.4 MB in milliseconds), so the kernels load, never compile.
ENV NUMBA_CACHE_DIR=/tmp/unsteady-frames/numba \
    UNSTEADY_FRAMES_NUMBA_SEED=/home/app/numba-seed
RUN python -m unsteady_frames.core.warm \
    && cp -a "$NUMBA_CACHE_DIR" "$UNSTEADY_FRAMES_NUMBA_SEED" \
    && rm -rf /tmp/unsteady-frames

# Checks the address the server recorded in UNSTEADY_FRAMES_PORT_FILE, so a
# container started with `unsteady-frames --port 9000` is checked on 9000.
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-m", "unsteady_frames.service.cli.healthcheck"]

CMD ["unsteady-frames"]
