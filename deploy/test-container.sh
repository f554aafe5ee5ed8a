#!/usr/bin/env bash
# The container image, for real: builds deploy/Dockerfile, runs amesh-server in it, adapts the chi
# case through it with the image's own CLI, then sends SIGTERM while a larger request is running
# and checks that the request completes and the container exits 0. With docker compose (or
# docker-compose) installed it also brings up deploy/compose.yaml's two replicas and runs its job.
#
#   deploy/test-container.sh            (from anywhere; about 15-30 min the first time, mostly
#                                        the image build; later runs reuse the base image)
#   deploy/test-container.sh --from-git (build context: `git archive HEAD`, not the work tree)
#   deploy/test-container.sh --no-build (reuse the image AMESH_IMAGE if it exists)
#   AMESH_CONTAINER_TESTS=1 ctest -L container     (the same, as the opt-in ctest; without the
#                                        variable the ctest (--if-enabled) skips)
#
# Needs a Docker engine. If none answers, and this runs as root, it installs Debian's docker.io
# and starts dockerd by hand (--iptables=false --bridge=none: containers use --network host),
# stopping it again at the end. Without a registry, the base image is made by debootstrap
# (bookworm, minbase) + docker import and passed to the Dockerfile's BUILD_BASE/RUNTIME_BASE.
# Environment: AMESH_CONTAINER_WORKDIR (default build/container: rootfs, dockerd state, outputs),
# DOCKER (the client), AMESH_BASE_IMAGE (an existing local base, e.g. debian:bookworm),
# AMESH_IMAGE (tag to build, default amesh:test), AMESH_CONTAINER_INSTALL=0 (never apt-get).
# Exit codes: 0 passed, 1 failed, 77 skipped (no engine could be started; the reason is printed).
set -euo pipefail
from_git=""
no_build=""
for arg in "$@"; do
  case "$arg" in
    --from-git) from_git=1 ;;
    --no-build) no_build=1 ;;
    --if-enabled)
      if [ "${AMESH_CONTAINER_TESTS:-0}" != 1 ]; then
        echo "test-container: SKIPPED: opt-in, set AMESH_CONTAINER_TESTS=1 to build and run the image"
        exit 77
      fi
      ;;
    -h | --help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "test-container.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${AMESH_CONTAINER_WORKDIR:-$repo/build/container}"
image="${AMESH_IMAGE:-amesh:test}"
base="${AMESH_BASE_IMAGE:-}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
t_start=$(date +%s)

say() { echo "test-container: $*" >&2; }
skip() {
  say "SKIPPED: $*"
  exit 77
}
fail() {
  say "FAILED: $*"
  exit 1
}
elapsed() { echo "$(($(date +%s) - t_start)) s"; }

# --- a Docker engine ------------------------------------------------------------------------------
# Debian's client first: it matches Debian's engine (another `docker` on PATH may be a bare client).
if [ -z "${DOCKER:-}" ]; then
  if [ -x /usr/bin/docker ]; then DOCKER=/usr/bin/docker; else DOCKER="$(command -v docker || true)"; fi
fi
started_dockerd=""
containers=()
cleanup() {
  set +e
  for c in "${containers[@]}"; do "$DOCKER" rm -f "$c" >/dev/null 2>&1; done
  if [ -n "$started_dockerd" ]; then
    kill -TERM "$started_dockerd" 2>/dev/null
    for _ in $(seq 100); do kill -0 "$started_dockerd" 2>/dev/null || break; sleep 0.1; done
  fi
}
trap cleanup EXIT

engine_up() { [ -n "$DOCKER" ] && "$DOCKER" info >/dev/null 2>&1; }

if ! engine_up; then
  if ! command -v dockerd >/dev/null 2>&1 && [ ! -x /usr/sbin/dockerd ]; then
    if [ "$(id -u)" -ne 0 ] || [ "${AMESH_CONTAINER_INSTALL:-1}" = 0 ]; then
      skip "no Docker engine answers and dockerd is not installed (as root: apt-get install docker.io)"
    fi
    say "installing Debian's docker.io"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      -o DPkg::Lock::Timeout=600 docker.io >"$work/apt-docker.log" 2>&1 ||
      skip "apt-get install docker.io failed (see $work/apt-docker.log)"
    DOCKER=/usr/bin/docker
  fi
  [ "$(id -u)" -eq 0 ] || skip "no Docker engine answers and starting dockerd needs root"
  dockerd_bin="$(command -v dockerd || echo /usr/sbin/dockerd)"
  sock="$work/docker.sock"
  mkdir -p "$work/docker-root"
  say "starting $dockerd_bin (log: $work/dockerd.log)"
  "$dockerd_bin" --iptables=false --bridge=none --host "unix://$sock" \
    --data-root "$work/docker-root" --exec-root "/run/amesh-docker-$$" \
    --pidfile "/run/amesh-docker-$$.pid" >"$work/dockerd.log" 2>&1 &
  started_dockerd=$!
  export DOCKER_HOST="unix://$sock"
  [ -n "$DOCKER" ] || DOCKER=/usr/bin/docker
  for _ in $(seq 60); do
    engine_up && break
    kill -0 "$started_dockerd" 2>/dev/null || break
    sleep 0.5
  done
  if ! engine_up; then
    tail -5 "$work/dockerd.log" >&2 || true
    skip "dockerd did not start (see $work/dockerd.log)"
  fi
fi
export DOCKER_BUILDKIT=0  # the classic builder: no BuildKit frontend image to pull
say "engine: $("$DOCKER" version --format '{{.Server.Version}}' 2>/dev/null) via $DOCKER"

# --- a base image -------------------------------------------------------------------------------
if [ -z "$base" ]; then
  base=amesh-base:bookworm
  if ! "$DOCKER" image inspect "$base" >/dev/null 2>&1; then
    rootfs="$work/rootfs-bookworm"
    if [ ! -x "$rootfs/bin/bash" ]; then
      if ! command -v debootstrap >/dev/null 2>&1; then
        [ "$(id -u)" -eq 0 ] && [ "${AMESH_CONTAINER_INSTALL:-1}" != 0 ] ||
          skip "no base image and no debootstrap to make one (set AMESH_BASE_IMAGE)"
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
          -o DPkg::Lock::Timeout=600 debootstrap >"$work/apt-debootstrap.log" 2>&1 ||
          skip "apt-get install debootstrap failed"
      fi
      say "debootstrap bookworm (minbase) into $rootfs"
      debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian \
        >"$work/debootstrap.log" 2>&1 || fail "debootstrap failed (see $work/debootstrap.log)"
    fi
    rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
    say "docker import $base"
    tar -C "$rootfs" --exclude=./proc --exclude=./sys --exclude=./dev -c . |
      "$DOCKER" import --change 'CMD ["/bin/bash"]' - "$base" >/dev/null
  fi
fi
say "base image $base ($(elapsed))"

# --- the image ----------------------------------------------------------------------------------
t_build=$(date +%s)
build_args=(build --network host --build-arg BUILD_BASE="$base" --build-arg RUNTIME_BASE="$base"
  --build-arg BUILD_JOBS="${AMESH_BUILD_JOBS:-2}" -t "$image")
if [ -n "$from_git" ]; then
  build() { git -C "$repo" archive --format=tar HEAD | "$DOCKER" "${build_args[@]}" -f deploy/Dockerfile -; }
else
  build() { "$DOCKER" "${build_args[@]}" -f "$repo/deploy/Dockerfile" "$repo"; }
fi
if [ -n "$no_build" ] && "$DOCKER" image inspect "$image" >/dev/null 2>&1; then
  say "--no-build: reusing $image (built $("$DOCKER" image inspect -f '{{.Created}}' "$image"))"
else
  say "docker build -t $image (log: $work/build.log)"
  if ! build >"$work/build.log" 2>&1; then
    tail -30 "$work/build.log" >&2
    fail "docker build failed (see $work/build.log)"
  fi
  say "built $image in $(($(date +%s) - t_build)) s"
fi
say "image size $("$DOCKER" image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}')"
[ "$("$DOCKER" image inspect -f '{{.Config.User}}' "$image")" = "10001:10001" ] ||
  fail "the image does not run as the non-root user 10001"
[ "$("$DOCKER" run --rm --entrypoint id "$image" -u)" = 10001 ] || fail "id -u is not 10001"

# --- run it -------------------------------------------------------------------------------------
port="${AMESH_TEST_PORT:-$((20000 + RANDOM % 20000))}"
mport=$((port + 1))
server="amesh-test-server-$$"
containers+=("$server")
"$DOCKER" run -d --name "$server" --network host \
  -e AMESH_LISTEN="127.0.0.1:$port" -e AMESH_METRICS_LISTEN="127.0.0.1:$mport" \
  -e AMESH_GRACE_SECONDS=60 -e AMESH_MAX_CONCURRENT=2 "$image" >/dev/null
cli=("$DOCKER" run --rm --network host --entrypoint amesh)
ok=""
for _ in $(seq 50); do
  if "${cli[@]}" "$image" health --server "127.0.0.1:$port" >/dev/null 2>&1; then ok=1; break; fi
  sleep 0.2
done
[ -n "$ok" ] || { "$DOCKER" logs "$server" >&2; fail "the server never became SERVING"; }
say "server SERVING on 127.0.0.1:$port ($(elapsed))"

out="$work/out"
rm -rf "$out" && mkdir -p "$out" && chmod 0777 "$out"
"${cli[@]}" -v "$out:/data" "$image" adapt --server "127.0.0.1:$port" --case chi --quiet \
  --out /data/chi.mesh --stats /data/chi.json --picture /data/chi.svg >"$out/report.txt" ||
  fail "amesh adapt --case chi through the container failed"
for f in chi.mesh chi.json chi.svg; do [ -s "$out/$f" ] || fail "$f was not written"; done
/usr/bin/python3 - "$out/chi.json" <<'EOF' || fail "chi.json is not a valid report"
import json, sys
r = json.load(open(sys.argv[1]))
r = r.get("report", r)  # the CLI's summary or the bare quality report
n, ok = r.get("nv", 0), r.get("valid", {}).get("ok")
assert n > 1000 and ok is True, f"nv = {n}, valid.ok = {ok}"
print(f"test-container: chi through the container: {n} vertices, valid", file=sys.stderr)
EOF

# --- SIGTERM during a request -------------------------------------------------------------------
metrics() { /usr/bin/python3 -c "import urllib.request,sys; print(urllib.request.urlopen('http://127.0.0.1:$mport/metrics', timeout=2).read().decode())" 2>/dev/null; }
"${cli[@]}" -v "$out:/data" "$image" adapt --server "127.0.0.1:$port" --case chi --scale 8 \
  --quiet --out /data/chi8.mesh --stats /data/chi8.json >"$out/report8.txt" 2>"$out/adapt8.err" &
job=$!
caught=""
for _ in $(seq 300); do
  if metrics | grep -Eq '^amesh_requests_in_flight [1-9]'; then caught=1; break; fi
  sleep 0.05
done
[ -n "$caught" ] || fail "the large request was never seen in flight"
t_term=$(date +%s.%N)
"$DOCKER" kill --signal TERM "$server" >/dev/null
job_rc=0
wait "$job" || job_rc=$?
code="$("$DOCKER" wait "$server")"
t_end=$(date +%s.%N)
"$DOCKER" logs "$server" >"$out/server.log" 2>&1
[ "$job_rc" -eq 0 ] || { cat "$out/adapt8.err" >&2; fail "the request in flight at SIGTERM failed (exit $job_rc)"; }
[ -s "$out/chi8.mesh" ] || fail "the request in flight at SIGTERM wrote no mesh"
[ "$code" = 0 ] || { tail -20 "$out/server.log" >&2; fail "the container exited $code after SIGTERM"; }
grep -q '"draining"' "$out/server.log" || fail "the server log has no drain"
grep -q '"stopped"' "$out/server.log" || fail "the server log has no stop"
say "SIGTERM with a request in flight: the request completed, exit 0, $(
  awk -v a="$t_term" -v b="$t_end" 'BEGIN {printf "%.1f", b - a}') s from SIGTERM to exit"

# --- compose: two replicas and the one-shot CLI job ---------------------------------------------
compose=()
if "$DOCKER" compose version >/dev/null 2>&1; then compose=("$DOCKER" compose)
elif command -v docker-compose >/dev/null 2>&1; then compose=(docker-compose); fi
if [ ${#compose[@]} -eq 0 ]; then
  say "note: no docker compose / docker-compose: deploy/compose.yaml not run"
else
  project="amesh-test-$$"
  dc=("${compose[@]}" -f "$repo/deploy/compose.yaml" -p "$project" --profile replicas)
  export AMESH_IMAGE="$image" AMESH_PORT=$((port + 2)) AMESH_METRICS_PORT=$((port + 3))
  compose_down() { "${dc[@]}" down -v >/dev/null 2>&1 || true; }
  trap 'compose_down; cleanup' EXIT
  if ! "${dc[@]}" up -d --no-build >"$work/compose.log" 2>&1; then
    # A user-defined bridge network needs a kernel and engine that allow it: not the image's fault.
    if grep -qi "network" "$work/compose.log"; then
      say "note: compose could not create its network here (see $work/compose.log): not run"
    else
      tail -20 "$work/compose.log" >&2
      fail "docker compose up failed"
    fi
  else
    "${dc[@]}" run --rm adapt >"$out/compose-adapt.txt" 2>&1 ||
      { tail -20 "$out/compose-adapt.txt" >&2; fail "the compose job (amesh adapt via dns:///amesh:50051) failed"; }
    grep -q "valid       yes" "$out/compose-adapt.txt" || fail "the compose job's mesh is not valid"
    healthy=0
    for _ in $(seq 60); do
      healthy=$("$DOCKER" ps --filter "name=$project" --format '{{.Status}}' | grep -c '(healthy)' || true)
      [ "$healthy" = 2 ] && break
      sleep 0.5
    done
    [ "$healthy" = 2 ] || fail "the two compose replicas are not both healthy ($healthy)"
    t_down=$(date +%s)
    compose_down
    say "compose: 2 healthy replicas, the chi job via dns:///amesh:50051 OK, down in $(($(date +%s) - t_down)) s"
  fi
fi
say "PASSED in $(elapsed)"
