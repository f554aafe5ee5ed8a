#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds, tests.
#   scripts/test.sh            (preset dev; AMESH_PRESET=asan scripts/test.sh for sanitizers)
#
# After the dev suite, the hostile-input checks (docs/fuzzing.md), with only the targets they
# need: the fuzz harnesses over their seeds for AMESH_FUZZ_SECONDS each and the service tests
# under ASan+UBSan, both in the fuzz tree (preset fuzz); with AMESH_SANITIZERS=all also the
# server's concurrency tests under TSan (preset tsan: a third build of the core, so opt-in to keep
# CI well under its time budget). AMESH_SANITIZERS=0 skips them; a list (fuzz,asan,tsan) picks.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${AMESH_PRESET:-dev}"
jobs="$(nproc)"
bash deploy/install-deps.sh
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"

checks="${AMESH_SANITIZERS:-fuzz,asan}"
[ "$checks" != 0 ] || exit 0
[ "$checks" != all ] || checks=fuzz,asan,tsan
wants() { [[ ",$checks," == *",$1,"* ]]; }
step() {
  local t0=$SECONDS
  "$@"
  echo "test.sh: '$*' took $((SECONDS - t0)) s"
}

if wants fuzz || wants asan; then
  step cmake --preset fuzz -DAMESH_FUZZ_SECONDS="${AMESH_FUZZ_SECONDS:-20}"
fi
if wants fuzz; then
  step cmake --build --preset fuzz -j "$jobs" --target medit_read_fuzz gmsh_read_fuzz \
    sol_read_fuzz upload_fuzz adapt_fuzz
  step ctest --preset fuzz -j "$jobs"
fi
if wants asan; then
  # The service and server suites of tests/server/CMakeLists.txt (the preset selects their tests).
  step cmake --build --preset fuzz -j "$jobs" --target upload_test service_test tls_auth_test \
    transfer_service_test server_process_test
  step ctest --preset fuzz-service -j "$jobs"
fi
if wants tsan; then
  step cmake --preset tsan
  step cmake --build --preset tsan -j "$jobs" --target service_test
  step ctest --preset tsan -j "$jobs"
fi
