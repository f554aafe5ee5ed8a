#!/usr/bin/env bash
# The main job end to end on a fresh Debian 12 machine: installs what is missing, builds,
# starts amesh-server on loopback, adapts the chi case through it with the amesh CLI, writes
# the mesh, the statistics and a picture into out/, stops the server.
#   scripts/demo.sh [CASE]     (default chi)
set -euo pipefail
cd "$(dirname "$0")/.."
case_name="${1:-chi}"
bash deploy/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
bin=build/release
mkdir -p out
if [ -x "$bin/server/amesh-server" ]; then
  port="${AMESH_DEMO_PORT:-50551}"
  "$bin/server/amesh-server" --listen "127.0.0.1:$port" --log-level info &
  server=$!
  trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null || true' EXIT
  for _ in $(seq 50); do
    "$bin/client/cli/amesh" health --server "127.0.0.1:$port" >/dev/null 2>&1 && break
    sleep 0.1
  done
  "$bin/client/cli/amesh" adapt --server "127.0.0.1:$port" --case "$case_name" \
    --out "out/$case_name.mesh" --stats "out/$case_name.json" --picture "out/$case_name.svg"
else
  echo "demo.sh: amesh-server not built; running the mesher in-process" >&2
  "$bin/client/cli/amesh" adapt --local --case "$case_name" \
    --out "out/$case_name.mesh" --stats "out/$case_name.json" --picture "out/$case_name.svg"
fi
echo "wrote out/$case_name.mesh out/$case_name.json out/$case_name.svg"
