#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds, tests.
#   scripts/test.sh            (preset dev; AMESH_PRESET=asan scripts/test.sh for sanitizers)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${AMESH_PRESET:-dev}"
bash deploy/install-deps.sh
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)"
