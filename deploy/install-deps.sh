#!/usr/bin/env bash
# Installs every Debian package amesh needs to build, test and run, on Debian 12 (bookworm).
# Idempotent and non-interactive; run as root (or with sudo available).
#
#   deploy/install-deps.sh            build + test + runtime dependencies
#   deploy/install-deps.sh --bench    also the optional comparison tools (freefem++ for ffbamg)
#   deploy/install-deps.sh --runtime  only the shared libraries amesh-server needs at run time
#   deploy/install-deps.sh --image    only what compiling amesh-server and the CLI needs
#                                     (the build stage of deploy/Dockerfile: no tests, no Python)
#
# The container test (deploy/test-container.sh) installs a Docker engine itself; it is not here.
# Waits for the dpkg lock instead of failing when another apt is running.
set -euo pipefail

mode=build
for arg in "$@"; do
  case "$arg" in
    --bench) mode=bench ;;
    --runtime) mode=runtime ;;
    --image) mode=image ;;
    -h | --help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

build_pkgs=(
  build-essential cmake ninja-build ccache pkg-config git clang-format
  # libFuzzer and the sanitizer runtimes of the fuzz preset (tests/fuzz, docs/fuzzing.md)
  clang libclang-rt-14-dev
  libeigen3-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libgrpc++-dev libgrpc-dev protobuf-compiler protobuf-compiler-grpc libprotobuf-dev
  prometheus-cpp-dev
  libcgal-dev libgmp-dev libmpfr-dev
  python3 python3-numpy python3-grpcio python3-protobuf python3-matplotlib
  openssl
  yamllint
)
# The compile-only subset (amesh-server and the amesh CLI, -DAMESH_BUILD_TESTS=OFF).
image_pkgs=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgrpc++-dev libgrpc-dev protobuf-compiler protobuf-compiler-grpc libprotobuf-dev
  prometheus-cpp-dev libcgal-dev libgmp-dev libmpfr-dev
)
runtime_pkgs=(
  libgrpc++1.51 libprotobuf32 libspdlog1.10 libfmt9
  libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 libgmp10 libmpfr6 ca-certificates
)
bench_pkgs=(freefem++)

case "$mode" in
  build) pkgs=("${build_pkgs[@]}") ;;
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  image) pkgs=("${image_pkgs[@]}") ;;
  bench) pkgs=("${build_pkgs[@]}" "${bench_pkgs[@]}") ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#pkgs[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps.sh: missing packages (${missing[*]}) and not root; rerun as root" >&2
    exit 1
  fi
fi

export DEBIAN_FRONTEND=noninteractive
apt_opts=(-y -q --no-install-recommends -o DPkg::Lock::Timeout=600)
echo "install-deps.sh: installing ${missing[*]}"
# An out-of-date package list is the usual cause of a failed install on a fresh machine.
$SUDO apt-get -o DPkg::Lock::Timeout=600 update -q
$SUDO apt-get install "${apt_opts[@]}" "${missing[@]}"
