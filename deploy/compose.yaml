# One replica on one host:
#   scripts/wheelhouse.sh && docker compose -f deploy/compose.yaml up --build
# For more replicas behind a load balancer use deploy/kubernetes/ (README, "Scaling out").
name: unsteady-frames
services:
  api:
    image: unsteady-frames:0.2.0
    build:
      context: ..
      args:
        BASE_IMAGE: python:3.11-slim
    ports:
      - "127.0.0.1:8000:8000"
    environment:
      UNSTEADY_FRAMES_HOST: "0.0.0.0"
      UNSTEADY_FRAMES_PORT: "8000"
      UNSTEADY_FRAMES_WORKERS: "1"
      UNSTEADY_FRAMES_MAX_CONCURRENT: "2"
      UNSTEADY_FRAMES_QUEUE_SIZE: "8"
      UNSTEADY_FRAMES_REQUEST_TIMEOUT_S: "10"
      UNSTEADY_FRAMES_MAX_REQUEST_MEMORY_MB: "512"
      UNSTEADY_FRAMES_SHUTDOWN_TIMEOUT_S: "10"
      UNSTEADY_FRAMES_MAX_SPOOL_MB: "512"
    # The image's HEALTHCHECK (python -m unsteady_frames.service.cli.healthcheck) applies.
    stop_grace_period: 15s
    read_only: true
    volumes:
      # On disk, not in memory: long answers are spooled to /tmp.
      - spool:/tmp
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    deploy:
      resources:
        reservations:
          cpus: "1"
          memory: 1g
        limits:
          cpus: "2"
          memory: 1536m
    restart: unless-stopped
volumes:
  spool: {}
