#!/usr/bin/env bash
# seatbench developer entry point: installs missing Debian packages, builds, runs.
#   ./dev.sh run [seatbench run options]   the default scenario matrix
#   ./dev.sh test                          the whole test suite (CTest)
#   ./dev.sh seatbench ARGS...             any seatbench command
#   ./dev.sh bench [benchmark options]     the micro benchmarks (JSON: results/out/micro.json)
#   ./dev.sh build | deps
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${SEATBENCH_BUILD_DIR:-build}
BUILD_TYPE=${SEATBENCH_BUILD_TYPE:-Release}
PACKAGES=(cmake g++ make pkg-config libeigen3-dev nlohmann-json3-dev libfftw3-dev
          libbenchmark-dev catch2 libcli11-dev gnuplot-nox)

deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  deps
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" >/dev/null
  cmake --build "$BUILD_DIR" -j"$(nproc)"
}

cmd=${1:-run}
[ $# -gt 0 ] && shift
case "$cmd" in
  deps) deps ;;
  build) build ;;
  run) build; "$BUILD_DIR/bench/seatbench" run "$@" ;;
  seatbench) build; "$BUILD_DIR/bench/seatbench" "$@" ;;
  bench) build; mkdir -p results/out
         "$BUILD_DIR/bench/seatbench_micro" --benchmark_out=results/out/micro.json \
           --benchmark_out_format=json "$@" ;;
  test) build; ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@" ;;
  *) echo "usage: ./dev.sh run|test|bench|seatbench ARGS|build|deps" >&2; exit 2 ;;
esac
