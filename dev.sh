#!/usr/bin/env bash
# seatbench developer entry point: installs missing Debian packages, builds, runs.
#   ./dev.sh run [seatbench run options]   the default scenario matrix
#   ./dev.sh test                          the whole test suite (CTest)
#   ./dev.sh seatbench ARGS...             any seatbench command
#   ./dev.sh python [ARGS...]              Debian's python3 with the seatbench module importable, in
#                                          the caller's folder (the build's lines go to stderr)
#   ./dev.sh bench [benchmark options]     the micro benchmarks (JSON: results/out/micro.json)
#   ./dev.sh report-check                  the report test in a real browser (installs chromium)
#   ./dev.sh retune-seat [tune options]    regenerate the seat preset's tuned gains (~30 min on 2 cores)
#   ./dev.sh docs [--headline]             rewrite the pages generated from the binary (tools/gen_docs.sh:
#                                          docs/reference/, the headline blocks; --headline also runs
#                                          the default job for docs/reference/headline.md)
#   ./dev.sh build | deps
# CI stages (`./dev.sh ci`, which .ci/run runs: build, test, baseline, then these; docs/regression.md
# "CI stages"):
#   ./dev.sh tidy                          clang-tidy (.clang-tidy) over the sources (build-tidy)
#   ./dev.sh asan                          the whole suite built by clang with ASan + UBSan (build-san)
#   ./dev.sh fuzz [SECONDS]                each libFuzzer target for SECONDS, default 30 (build-san)
#   ./dev.sh ci                            every stage in order with its time (SEATBENCH_WERROR=ON);
#                                          SEATBENCH_FUZZ_SECONDS sets the fuzz stage's seconds
#                                          (default 60)
# SEATBENCH_WERROR=ON makes warnings on the project's own code errors (CI sets it).
set -euo pipefail
CALLER_DIR=$PWD
cd "$(dirname "$0")"

BUILD_DIR=${SEATBENCH_BUILD_DIR:-build}
BUILD_TYPE=${SEATBENCH_BUILD_TYPE:-Release}
WERROR=${SEATBENCH_WERROR:-OFF}
JOBS=$(nproc)
PACKAGES=(cmake g++ make ninja-build pkg-config libeigen3-dev nlohmann-json3-dev libfftw3-dev
          libbenchmark-dev catch2 libcli11-dev gnuplot-nox
          pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest)
# the sanitizer, clang-tidy and libFuzzer stages also need clang 14 and its runtimes
CI_PACKAGES=(clang-14 clang-tidy-14 libclang-rt-14-dev)
FUZZ_TARGETS=(params_json matrix_json tolerances_json damper_json rig_csv road_csv link_datagram)

deps() {
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# cmake -S . -B DIR ARGS... with Ninja (it starts a library's objects before the libraries
# below it are linked); a folder configured with another generator is configured anew
configure() {
  local dir=$1
  shift
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  cmake -G Ninja -S . -B "$dir" "$@" >/dev/null
}

build() {
  deps
  configure "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DSEATBENCH_WERROR="$WERROR"
  cmake --build "$BUILD_DIR" -j"$JOBS"
}

# One clang 14 build with AddressSanitizer + UndefinedBehaviorSanitizer (-O1 -g1, assertions
# on) serves the asan and fuzz stages: the whole test suite and the libFuzzer targets are built
# from the same instrumented objects (libraries with libFuzzer's coverage hooks; only the fuzz
# targets link its main). Any sanitizer finding aborts the test or fuzz run that hit it. Its
# warnings are always errors: it is a check build, and a second compiler's -Wall -Wextra
# -Wpedantic (one setting also keeps `asan` and `ci` from rebuilding it for each other).
san_build() {
  deps "${CI_PACKAGES[@]}"
  # the Python module stays out: an ASan library cannot be loaded into Debian's python3
  CC=clang-14 CXX=clang++-14 configure build-san -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g1 -O1" \
    -DCMAKE_C_FLAGS_DEBUG="-g1 -O1" -DSEATBENCH_SANITIZE=address,undefined -DSEATBENCH_BUILD_FUZZERS=ON \
    -DSEATBENCH_BUILD_BENCHMARKS=OFF -DSEATBENCH_BUILD_PYTHON=OFF -DSEATBENCH_WERROR=ON >/dev/null
  cmake --build build-san -j"$JOBS"
}

asan() {
  san_build
  # CTest starts the costliest tests first when it knows their costs: give it the Release
  # suite's (the test stage's) on a fresh folder (measured: 308 s -> 279 s for the suite)
  if [ -f "$BUILD_DIR/Testing/Temporary/CTestCostData.txt" ] && [ ! -f build-san/Testing/Temporary/CTestCostData.txt ]; then
    mkdir -p build-san/Testing/Temporary
    cp "$BUILD_DIR/Testing/Temporary/CTestCostData.txt" build-san/Testing/Temporary/
  fi
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-san --output-on-failure -j"$JOBS" "$@"
}

# clang-tidy 14 over every project source, tests/ included (SEATBENCH_TIDY_TESTS=OFF: without,
# for a quicker look); a finding fails. It reads the unity build's batches (each of up to 16
# sources, as the build compiles them), so each header is parsed once per batch instead of once
# per source (measured: about a third of the CPU time file by file), and reports what it finds
# in every project file, headers of every folder included (not in the generated sources).
# bugprone-suspicious-include is off in this run (the batches' own #include of each .cpp is all it
# would flag; a project source that includes a .cpp is caught by review and the build's batches).
tidy() {
  local folders="io|plant|damper|controllers|scenarios|analysis|bench|python|fuzz"
  [ "${SEATBENCH_TIDY_TESTS:-ON}" = OFF ] || folders+="|tests"
  deps "${CI_PACKAGES[@]}"
  CXX=clang++-14 configure build-tidy -DCMAKE_BUILD_TYPE=Release -DSEATBENCH_UNITY=ON
  # the source a batch includes that the build writes (build_info), not written by configure
  cmake --build build-tidy --target bench/engine/build_info_generated.cpp >/dev/null
  # the checkout's path as a regex: its special characters (a '+' or '(' in a folder name) escaped
  local root
  root=$(pwd -P | sed 's/[][\\.^$*+?(){}|]/\\&/g')
  run-clang-tidy-14 -p build-tidy -j"$JOBS" -quiet -checks=-bugprone-suspicious-include \
    -header-filter="^$root/($folders)/" "$@" "^$root/(($folders)/|build-tidy/($folders)/.*/Unity/)"
}

# each libFuzzer target of build-san for SECONDS over a copy of the checked-in corpora; a crash,
# leak, timeout or out-of-memory input is written to build-san/crashes/ and fails
fuzz() {
  local seconds=${1:-30}
  san_build
  mkdir -p build-san/crashes
  # one target per core at a time (each libFuzzer process is single-threaded)
  local pids=() failed=0
  for t in "${FUZZ_TARGETS[@]}"; do
    fuzz_one "$t" "$seconds" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$JOBS" ]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
  return $failed
}

# one libFuzzer target for SECONDS; its log is build-san/fuzz_<target>.log
fuzz_one() {
  local t=$1 seconds=$2
  # new inputs go to a scratch corpus, never into tests/
  rm -rf "build-san/corpus/$t" && mkdir -p "build-san/corpus/$t"
  echo "fuzz_$t: ${seconds} s" >&2
  "build-san/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="build-san/crashes/$t-" \
    "build-san/corpus/$t" "tests/fuzz/corpus/$t" 2>"build-san/fuzz_$t.log" || {
      echo "fuzz_$t failed:" >&2; tail -n 60 "build-san/fuzz_$t.log" >&2; return 1; }
  echo "fuzz_$t: $(grep -E "stat::number_of_executed_units" "build-san/fuzz_$t.log")" >&2
}

# one CI stage, timed; the quick ones first so that a failure shows early
stage() {
  local name=$1 start=$SECONDS
  shift
  echo "== stage $name" >&2
  "$@"
  echo "== stage $name passed in $((SECONDS - start)) s" >&2
}

ci() {
  WERROR=ON
  local start=$SECONDS
  stage build build
  stage test ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS"
  stage baseline "$BUILD_DIR/bench/seatbench" baseline check --quiet --markdown "$BUILD_DIR/regression.md"
  stage tidy tidy
  # one sanitizer build (clang, ~11 min cold on 2 cores) serves both stages below
  stage asan asan
  stage fuzz fuzz "${SEATBENCH_FUZZ_SECONDS:-60}"
  echo "== all stages passed in $((SECONDS - start)) s" >&2
}

# the seat preset's tuned gains (its "tuned" section, the default matrix's <law>@tuned rows;
# docs/model.md §12.7): every law with gains by the same swarm and budget on training roads apart
# from the matrix's, the block-mean a_w ratio to 0 V passive with the end-stop penalty
RETUNE_SEAT_ARGS=(--controllers add,backstepping_smc,fuzzy_smc,groundhook,hybrid_skyhook_groundhook,lqr_clipped,sh_add,skyhook_continuous,skyhook_onoff,smc
                  --scenarios em1,em3,em5,em6,em8,iso_C_20,iso_D_20,iso_E_20 --relative --budget 64 --swarm 8
                  --training-seeds 2 --holdout-seeds 2 --duration 50 --max-stroke 0.04 --max-saturation 1)

cmd=${1:-run}
[ $# -gt 0 ] && shift
case "$cmd" in
  deps) deps ;;
  build) build ;;
  run) build; "$BUILD_DIR/bench/seatbench" run "$@" ;;
  seatbench) build; "$BUILD_DIR/bench/seatbench" "$@" ;;
  # the script's own stdout only, and its relative paths (the script, --out) from the caller's folder
  python) build >&2
          python_dir=$BUILD_DIR/python
          [[ $python_dir = /* ]] || python_dir=$PWD/$python_dir
          cd "$CALLER_DIR"
          PYTHONPATH="$python_dir${PYTHONPATH:+:$PYTHONPATH}" exec /usr/bin/python3 "$@" ;;
  bench) build; mkdir -p results/out
         "$BUILD_DIR/bench/seatbench_micro" --benchmark_out=results/out/micro.json \
           --benchmark_out_format=json "$@" ;;
  test) build; ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" "$@" ;;
  report-check) deps chromium; build
                ctest --test-dir "$BUILD_DIR" --output-on-failure -R "report fits" ;;
  asan) asan "$@" ;;
  tidy) tidy "$@" ;;
  fuzz) fuzz "$@" ;;
  ci) ci ;;
  docs) build; tools/gen_docs.sh --bin "$BUILD_DIR/bench/seatbench" "$@" ;;
  retune-seat) build
               "$BUILD_DIR/bench/seatbench" tune --preset seat "${RETUNE_SEAT_ARGS[@]}" --out results/out/retune-seat "$@"
               cp results/out/retune-seat/preset_with_tuned.json bench/engine/presets/seat.json
               echo "bench/engine/presets/seat.json: its tuned section rewritten; rebuild, then ./dev.sh run" >&2 ;;
  *) echo "usage: ./dev.sh run|test|bench|seatbench ARGS|python ARGS|build|deps|report-check|asan|tidy|fuzz [SECONDS]|ci|retune-seat|docs [--headline]" >&2
     exit 2 ;;
esac
