#!/usr/bin/env bash
# The sensor models see the trial only through its products: from sim/ they include nothing but
# the header-only sim/timeline.h and sim/onboard_estimator.h, and lagr_sensors links neither
# lagr_sim nor MuJoCo. Usage: check_sensor_deps.sh SOURCE_DIR
set -euo pipefail
src=$1
mapfile -t files < <(find "$src/sensors" -name '*.h' -o -name '*.cc')
[ "${#files[@]}" -gt 0 ] || { echo "no sensors/ sources found under $src"; exit 1; }
bad=$(grep -Hn '#include "sim/\|#include <mujoco' "${files[@]}" |
      grep -v '#include "sim/timeline.h"\|#include "sim/onboard_estimator.h"' || true)
if [ -n "$bad" ]; then
  echo "sensors/ includes the simulator beyond its products:"; echo "$bad"; exit 1
fi
if grep -n 'lagr_sim\b\|mujoco' "$src/sensors/CMakeLists.txt"; then
  echo "sensors/CMakeLists.txt links the simulator"; exit 1
fi
echo "sensors/: ${#files[@]} files, from sim/ only the timeline and the estimator interface"
