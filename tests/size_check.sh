#!/usr/bin/env bash
# Outside tests/: no source file over 700 lines and no function over 150 (issue 9). A function
# is a body that opens at column 0 (Google style does not indent namespaces) and closes at the
# next "}" in column 0; class, struct, enum and namespace blocks and initialiser tables are not
# functions. Lists every offender and fails if there is one.
# usage: size_check.sh SOURCE_DIR [MAX_FILE_LINES [MAX_FUNCTION_LINES]]
set -euo pipefail
src="$1"
max_file="${2:-700}"
max_fn="${3:-150}"
cd "$src"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h' | grep -v '^tests/')
else
  mapfile -t files < <(find . -path ./build -prune -o -path ./out -prune -o -path ./tests -prune -o \
    \( -name '*.cc' -o -name '*.h' \) -print | sed 's|^\./||')
fi
[ ${#files[@]} -gt 0 ] || { echo "size_check: no source files under $src"; exit 1; }
bad=0
for f in "${files[@]}"; do
  n=$(wc -l <"$f")
  if [ "$n" -gt "$max_file" ]; then
    echo "size_check: $f has $n lines (at most $max_file)"
    bad=1
  fi
done
long=$(awk -v max="$max_fn" '
  FNR == 1 { open = 0 }
  !open && /^[A-Za-z_].*[)] *(const)? *(noexcept)? *(override)? *[{]$/ &&
      !/^(namespace|class|struct|enum|union|extern|template)/ && !/=/ {
    open = 1; start = FNR; head = $0; next
  }
  !open && /^[A-Za-z_].*[)] *(const)? *(noexcept)? *(override)? *:.*[{]$/ &&
      !/^(namespace|class|struct|enum|union|extern|template)/ {
    open = 1; start = FNR; head = $0; next
  }
  open && /^}/ {
    len = FNR - start + 1
    if (len > max) printf "size_check: %s:%d: a function of %d lines (at most %d): %s\n", FILENAME, start, len, max, substr(head, 1, 80)
    open = 0
  }' "${files[@]}")
if [ -n "$long" ]; then
  echo "$long"
  bad=1
fi
if [ "$bad" -ne 0 ]; then exit 1; fi
echo "size_check: ${#files[@]} files within $max_file lines, every function within $max_fn"
