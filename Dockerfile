# Unsteady Frames service: docker build -t unsteady-frames . && docker run -p 8000:8000 unsteady-frames
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    UNSTEADY_FRAMES_HOST=0.0.0.0 \
    UNSTEADY_FRAMES_PORT=8000

RUN groupadd --gid 10001 app && useradd --no-log-init --create-home --uid 10001 --gid 10001 app

WORKDIR /app
COPY pyproject.toml README.md ./
COPY core ./core
COPY service ./service
RUN pip install --no-cache-dir .

USER 10001:10001
EXPOSE 8000

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:' + os.environ.get('UNSTEADY_FRAMES_PORT', '8000') + '/healthz', timeout=4)"]

CMD ["unsteady-frames"]
