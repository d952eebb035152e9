#!/usr/bin/env bash
# The test command of the README and of CI: installs the dependencies, builds a release and an
# ASan+UBSan build, runs the whole suite on the first and all but the `slow` label on the second.
# LAGR_SKIP_ASAN=1 skips the sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"
if [ "${LAGR_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --preset asan -j "$jobs" -LE slow
fi
./build/release/tools/lagrsim_bench
./build/release/tools/lagrsim_bench_proprio
