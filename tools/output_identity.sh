#!/usr/bin/env bash
# Byte-identity of the main job's outputs across a change that must not change behaviour
# (refactors). `record DIR MANIFEST` writes the SHA-256 of every file under the main job's output
# folder DIR; `check DIR MANIFEST` recomputes them and fails, listing every file that differs,
# is missing or is new. `run MANIFEST` runs the main job (tools/run_main.sh) and checks
# out/default against MANIFEST.
#
# tests/golden/main_job.sha256 was recorded from the commit it names, on a 2-core Debian 12 x86-64
# machine like CI's. Floating-point results of libm and Mesa's llvmpipe can depend on the CPU's
# instruction set, so compare on the same kind of machine (or record a base on yours first:
# check out the base commit, `run_main.sh`, `record`).
set -euo pipefail
manifest() {
  local dir=$1
  [ -d "$dir" ] || { echo "output_identity: $dir: no such folder" >&2; exit 2; }
  (cd "$dir" && find . -type f ! -name '*.tmp*' | LC_ALL=C sort | xargs -d '\n' sha256sum)
}
cmd=${1:-}
case "$cmd" in
  record)
    [ $# -eq 3 ] || { echo "usage: $0 record DIR MANIFEST" >&2; exit 2; }
    manifest "$2" > "$3.tmp"
    mv "$3.tmp" "$3"
    echo "recorded $(wc -l < "$3") files of $2 in $3"
    ;;
  check)
    [ $# -eq 3 ] || { echo "usage: $0 check DIR MANIFEST" >&2; exit 2; }
    [ -s "$3" ] || { echo "output_identity: $3: empty or missing manifest" >&2; exit 2; }
    got=$(mktemp)
    trap 'rm -f "$got"' EXIT
    manifest "$2" > "$got"
    want_n=$(grep -vc '^#' "$3" || true)
    if diff <(grep -v '^#' "$3") "$got" > /dev/null; then
      echo "identical: all $want_n files of $2 match $3"
    else
      echo "DIFFERENT: files of $2 that differ from $3 (< expected, > got):"
      diff <(grep -v '^#' "$3" | awk '{print $2, $1}') <(awk '{print $2, $1}' "$got") | grep '^[<>]' || true
      exit 1
    fi
    ;;
  run)
    [ $# -eq 2 ] || { echo "usage: $0 run MANIFEST" >&2; exit 2; }
    cd "$(dirname "$0")/.."
    bash tools/run_main.sh
    bash tools/output_identity.sh check out/default "$2"
    ;;
  *)
    echo "usage: $0 record DIR MANIFEST | check DIR MANIFEST | run MANIFEST" >&2; exit 2 ;;
esac
