# amesh with Docker Compose: a server, optionally a second replica, and a one-shot CLI job that
# adapts the chi case through them.
#
#   docker compose -f deploy/compose.yaml up -d server             # one server on :50051
#   docker compose -f deploy/compose.yaml run --rm adapt           # chi -> volume amesh-results
#   docker compose -f deploy/compose.yaml --profile replicas up -d # + a second replica
#   docker compose -f deploy/compose.yaml down
#
# The servers share the network alias "amesh": the job's target dns:///amesh:50051 resolves to
# every replica and the client balances round-robin over them. Solvers on the host connect to
# 127.0.0.1:50051 (the first replica). Without a registry, build from local bases:
#   AMESH_BUILD_BASE=amesh-base:bookworm AMESH_RUNTIME_BASE=amesh-base:bookworm \
#     docker compose -f deploy/compose.yaml build

x-server: &server
  image: ${AMESH_IMAGE:-amesh:dev}
  environment:
    AMESH_MAX_CONCURRENT: "${AMESH_MAX_CONCURRENT:-2}"
    AMESH_QUEUE: "${AMESH_QUEUE:-8}"
    AMESH_MAX_VERTICES: "${AMESH_MAX_VERTICES:-10000000}"
    AMESH_GRACE_SECONDS: "30"
    AMESH_LOG_LEVEL: "${AMESH_LOG_LEVEL:-info}"
  # Longer than AMESH_GRACE_SECONDS: running calls finish before docker sends SIGKILL.
  stop_grace_period: 40s
  read_only: true
  tmpfs: [/tmp]
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  restart: unless-stopped
  networks:
    mesh:
      aliases: [amesh]

services:
  server:
    <<: *server
    build:
      context: ..
      dockerfile: deploy/Dockerfile
      args:
        BUILD_BASE: ${AMESH_BUILD_BASE:-debian:bookworm}
        RUNTIME_BASE: ${AMESH_RUNTIME_BASE:-debian:bookworm-slim}
    ports:
      - "127.0.0.1:${AMESH_PORT:-50051}:50051"
      - "127.0.0.1:${AMESH_METRICS_PORT:-9464}:9464"

  server-2:
    <<: *server
    profiles: [replicas]

  # One-shot job: `docker compose run --rm adapt` (or override the command with any `amesh`
  # subcommand). The results land in the named volume amesh-results (/data in the container).
  adapt:
    image: ${AMESH_IMAGE:-amesh:dev}
    profiles: [job]
    entrypoint: ["amesh"]
    command:
      - adapt
      - --server
      - dns:///amesh:50051
      - --case
      - chi
      - --out
      - /data/chi.mesh
      - --stats
      - /data/chi.json
      - --picture
      - /data/chi.svg
    depends_on:
      server:
        condition: service_healthy
    volumes:
      - amesh-results:/data
    networks: [mesh]

networks:
  mesh: {}

volumes:
  amesh-results: {}
