#!/usr/bin/env bash
# The test command of the README and of CI: installs the dependencies, builds a release and an
# ASan+UBSan build, runs all but the `full` label on the first and all but `slow` and `full` on the
# second.
# LAGR_SKIP_ASAN=1 skips the sanitizer build.
# Every phase prints its wall time ("[run_tests] PHASE: N s"), so CI logs show where time goes.
# The ASan build leaves out the benchmarks (run from the release build only; top CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
last=$SECONDS
phase() {
  echo "[run_tests] $1: $((SECONDS - last)) s (total $((SECONDS - start)) s)"
  last=$SECONDS
}
bash tools/setup.sh
phase setup
jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
phase "release build"
# `full`: the thesis experiments as a regression suite (about 15 minutes; docs/regression.md).
ctest --preset release -j "$jobs" -LE full
phase "release ctest"
if [ "${LAGR_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  phase "asan build"
  # Mesa (OSMesa, llvmpipe) keeps process-lifetime allocations: tests/sensors/mesa_lsan.supp.
  LSAN_OPTIONS=suppressions=$PWD/tests/sensors/mesa_lsan.supp \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --preset asan -j "$jobs" -LE "slow|full"
  phase "asan ctest"
fi
./build/release/tools/lagrsim_bench
./build/release/tools/lagrsim_bench_proprio
./build/release/tools/lagrsim_bench_trial
./build/release/tools/lagrsim_bench_lidar
./build/release/tools/lagrsim_bench_camera
./build/release/tools/lagrsim_bench_classifier
./build/release/tools/lagrsim_bench_vae
phase benchmarks
# The 380-run sensor selection on the simulated thesis locales (proprioception only): its
# "benchmark:" line gives the whole selection against one run alone x 380.
bench=build/release/bench
mkdir -p "$bench/logs"
for l in sea2-11 wood1-7 bush4-1 tree2-1 veg2-1; do
  ./build/release/tools/lagrsim simulate "scenarios/locales/$l.yaml" --out "$bench/logs/$l" --no-extero --force > /dev/null
done
sed -e 's#scenario: \.\./locales/\([a-z0-9-]*\)\.yaml#log: logs/\1#' -e '/role: vae/d' -e '/role: test/d' \
  scenarios/experiments/thesis.yaml > "$bench/suite.yaml"
./build/release/tools/lagrsim select-sensors "$bench/suite.yaml" --out "$bench/selection" --force | grep -E "^benchmark|^\| 1 \|"
phase "selection benchmark"
