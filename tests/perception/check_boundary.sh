#!/usr/bin/env bash
# The folder boundaries of DESIGN.md that a grep can check. Usage: check_boundary.sh SOURCE_DIR
# PERCEPTION_BINARY. Fails (exit 1), listing every violation, when
#  1. a perception/ source includes a header of ours outside core/, triallog/ and perception/
#     (the simulator's configuration language in scenarios/ included: the strict config reader
#     is core/config_io.h, the terrain classes triallog/terrain_class.h, the experiment-suite
#     language perception/experiment_suite.h), or a MuJoCo, Embree or OSMesa header, or the
#     perception binary links those libraries;
#  2. a source outside triallog/ handles TrialLog files itself: libsndfile (the WAVs), a PLY
#     header (the lidar clouds), or a YAML load of trial.yaml (the reader is triallog/);
#  3. core/ depends on another folder of ours (tests/core/check_core_deps.sh).
# An empty list of sources or libraries is itself a failure: a check that sees nothing proves
# nothing.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 SOURCE_DIR PERCEPTION_BINARY" >&2; exit 2; }
src=$1 bin=$2
fail=0
violation() { echo "boundary: $1"; echo "$2" | sed 's/^/  /'; fail=1; }

mapfile -t perception < <(find "$src/perception" -name '*.h' -o -name '*.cc' | LC_ALL=C sort)
[ "${#perception[@]}" -gt 0 ] || { echo "boundary: no perception/ sources under $src"; exit 1; }
allowed='core/|triallog/|perception/'
bad=$(grep -HnE '#include *"' "${perception[@]}" | grep -vE "#include *\"($allowed)" || true)
[ -z "$bad" ] || violation "perception/ includes a folder other than core/, triallog/, perception/:" "$bad"
bad=$(grep -HnE '#include *[<"](mujoco/|embree3/|GL/)' "${perception[@]}" || true)
[ -z "$bad" ] || violation "perception/ includes simulator libraries:" "$bad"

[ -x "$bin" ] || { echo "boundary: $bin: no such executable"; exit 1; }
libs=$(ldd "$bin" | awk '{print $1}')
[ -n "$libs" ] || { echo "boundary: ldd lists no libraries for $bin"; exit 1; }
bad=$(echo "$libs" | grep -iE 'mujoco|embree|osmesa' || true)
[ -z "$bad" ] || violation "$(basename "$bin") links simulator libraries:" "$bad"

# Everything of ours outside triallog/ (tests write and break logs on purpose: not checked).
mapfile -t others < <(find "$src" \( -path "$src/triallog" -o -path "$src/tests" -o -path "$src/build" \
                        -o -path "$src/.git" -o -path "$src/out" \) -prune -o \
                        \( -name '*.h' -o -name '*.cc' \) -print | LC_ALL=C sort)
[ "${#others[@]}" -gt 0 ] || { echo "boundary: no sources outside triallog/ under $src"; exit 1; }
bad=$(grep -HnE '<sndfile\.h>|\bsf_(open|read|write|close)[a-z_]*\(' "${others[@]}" || true)
[ -z "$bad" ] || violation "libsndfile outside triallog/ (use triallog/wav.h):" "$bad"
bad=$(grep -HnE '"(ply|end_header)\\n|element vertex' "${others[@]}" || true)
[ -z "$bad" ] || violation "PLY reading or writing outside triallog/ (use triallog/lidar_ply.h, lidar_io.h):" "$bad"
bad=$(grep -HnE 'Load(File|YamlFile)?\(.*trial\.yaml' "${others[@]}" || true)
[ -z "$bad" ] || violation "trial.yaml parsed outside triallog/ (use triallog/trial_log.h):" "$bad"

bash "$src/tests/core/check_core_deps.sh" "$src" > /dev/null || {
  violation "core/ depends on another folder:" "$(bash "$src/tests/core/check_core_deps.sh" "$src" || true)"
}

[ "$fail" -eq 0 ] || exit 1
echo "boundaries ok: ${#perception[@]} perception/ files, ${#others[@]} files outside triallog/," \
     "$(echo "$libs" | wc -l) libraries of $(basename "$bin")"
