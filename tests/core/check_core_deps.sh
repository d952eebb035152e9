#!/usr/bin/env bash
# core/ depends on nothing of ours: every project include in core/ names core/, and lagr_core
# links no lagr_* library. Usage: check_core_deps.sh SOURCE_DIR
set -euo pipefail
src=$1
mapfile -t files < <(find "$src/core" -name '*.h' -o -name '*.cc')
[ "${#files[@]}" -gt 0 ] || { echo "no core/ sources found under $src"; exit 1; }
bad=$(grep -Hn '#include "' "${files[@]}" | grep -v '#include "core/' || true)
if [ -n "$bad" ]; then
  echo "core/ includes another folder of ours:"; echo "$bad"; exit 1
fi
if grep -n 'lagr_[a-z]*' "$src/core/CMakeLists.txt" | grep -v 'lagr_core\|lagr_target_defaults'; then
  echo "core/CMakeLists.txt links another lagr_ library"; exit 1
fi
echo "core/: ${#files[@]} files, no dependency on another folder"
