# amesh-server (and the amesh CLI) in a container. Build from the repository root:
#
#   docker build -f deploy/Dockerfile -t amesh:dev .
#   docker run --rm -p 50051:50051 -p 9464:9464 amesh:dev
#   docker run --rm --network host --entrypoint amesh amesh:dev health --server 127.0.0.1:50051
#
# Base images are build arguments, so that the image can be built from local bases when no
# registry is reachable (deploy/test-container.sh makes one with debootstrap + docker import):
#
#   docker build --network host --build-arg BUILD_BASE=amesh-base:bookworm \
#       --build-arg RUNTIME_BASE=amesh-base:bookworm -f deploy/Dockerfile -t amesh:dev .
#
# Configuration: the server reads every flag from an AMESH_* environment variable (see
# `amesh-server --help`); the defaults below listen on every interface, log JSON and serve
# Prometheus metrics on 9464. On SIGTERM the server drains for up to AMESH_GRACE_SECONDS (30 s):
# give `docker stop` more than that (docker stop -t 40, compose stop_grace_period).

ARG BUILD_BASE=debian:bookworm
ARG RUNTIME_BASE=debian:bookworm-slim

# --- build: compile amesh-server and the CLI on Debian bookworm ------------------------------
FROM ${BUILD_BASE} AS build
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN bash /src/deploy/install-deps.sh --image && rm -rf /var/lib/apt/lists/*
COPY . /src
ARG BUILD_JOBS=2
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAMESH_BUILD_TESTS=OFF \
        -DAMESH_BUILD_BENCH=OFF \
    && cmake --build /build -j "${BUILD_JOBS}" --target amesh-server amesh \
    && mkdir -p /out \
    && cp /build/server/amesh-server /build/client/cli/amesh /out/ \
    && strip /out/amesh-server /out/amesh \
    && /out/amesh-server --version

# --- runtime: bookworm-slim with the shared libraries only -------------------------------------
FROM ${RUNTIME_BASE} AS runtime
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime \
    && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
    && groupadd --system --gid 10001 amesh \
    && useradd --system --uid 10001 --gid amesh --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin amesh \
    && mkdir -p /data && chown 10001:10001 /data
COPY --from=build /out/amesh-server /out/amesh /usr/local/bin/
# Fails the build when a runtime library is missing.
RUN amesh-server --version && amesh --help >/dev/null

ENV AMESH_LISTEN=0.0.0.0:50051 \
    AMESH_METRICS_LISTEN=0.0.0.0:9464 \
    AMESH_LOG_FORMAT=json \
    AMESH_GRACE_SECONDS=30
EXPOSE 50051 9464
USER 10001:10001
# The CLI's working directory (compose mounts a volume there for the job's results).
WORKDIR /data
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD ["amesh", "health", "--server", "127.0.0.1:50051", "--timeout", "2"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["amesh-server"]
