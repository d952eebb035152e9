#!/usr/bin/env bash
# The boundary check must fail on a tree that breaks each rule: copies the sources (no build
# folder), checks that the clean copy passes, then plants one violation at a time and expects
# check_boundary.sh to fail naming it; and a binary that links MuJoCo in place of perception's.
# Usage: check_boundary_selftest.sh SOURCE_DIR BINARY SIMULATOR_BINARY
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 SOURCE_DIR BINARY SIMULATOR_BINARY" >&2; exit 2; }
src=$1 bin=$2 sim_bin=$3
check=$src/tests/perception/check_boundary.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fresh() {
  rm -rf "$work/t"
  mkdir -p "$work/t"
  for d in core scenarios scenes sim sensors triallog pipeline perception tools tests; do
    [ -d "$src/$d" ] && cp -r "$src/$d" "$work/t/$d"
  done
  rm -rf "$work/t/tests/data"
}
expect_fail() {  # NAME EXPECTED_TEXT (checks the binary $bin)
  if bash "$check" "$work/t" "$bin" > "$work/out" 2>&1; then
    echo "FAIL: the check passed a tree with $1"; exit 1
  fi
  grep -q "$2" "$work/out" || { echo "FAIL: $1: unclear message:"; cat "$work/out"; exit 1; }
  echo "ok: $1 is refused"
}
fresh
bash "$check" "$work/t" "$bin" > "$work/out" 2>&1 || { echo "FAIL: the clean copy fails:"; cat "$work/out"; exit 1; }
echo "ok: the clean copy passes"
echo '#include "sensors/lidar.h"' >> "$work/t/perception/metrics.h"
expect_fail "a sensors/ include in perception/" "includes a folder other than"
fresh
echo '#include "scenarios/scenario.h"' >> "$work/t/perception/dataset.h"
expect_fail "the simulator's scenario in perception/" "includes a folder other than"
fresh
echo '#include "scenarios/config_io.h"' >> "$work/t/perception/clock_sync.cc"
expect_fail "the simulator's config header in perception/" "includes a folder other than"
fresh
echo '#include "scenarios/terrain_class.h"' >> "$work/t/perception/metrics.h"
expect_fail "the simulator's class aliases in perception/" "includes a folder other than"
fresh
echo '#include <sndfile.h>' >> "$work/t/tools/signal_table.cc"
expect_fail "libsndfile in tools/" "libsndfile outside triallog/"
fresh
echo 'const char* kHead = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n";' >> "$work/t/pipeline/extero.cc"
expect_fail "a PLY header in pipeline/" "PLY reading or writing outside triallog/"
fresh
echo 'auto n = YAML::LoadFile(dir + "/trial.yaml");' >> "$work/t/tools/extero_truth.cc"
expect_fail "trial.yaml parsed in tools/" "trial.yaml parsed outside triallog/"
fresh
echo '#include "scenes/scene.h"' >> "$work/t/core/format.h"
expect_fail "core/ including scenes/" "core/ depends on another folder"
fresh
bin=$sim_bin expect_fail "a binary linking MuJoCo" "links simulator libraries"
rm -rf "$work/t/perception"
mkdir "$work/t/perception"
expect_fail "no perception/ sources" "no perception/ sources"
