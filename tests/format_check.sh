#!/usr/bin/env bash
# Every C++ file of the project is formatted by the repository's .clang-format (Google style at
# 100 columns). Lists the files clang-format would change and fails if there is one.
# usage: format_check.sh SOURCE_DIR
set -euo pipefail
src="$1"
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (tools/setup.sh installs it)"; exit 1; }
cd "$src"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o -path ./out -prune -o \( -name '*.cc' -o -name '*.h' \) -print)
fi
[ ${#files[@]} -gt 0 ] || { echo "format_check: no C++ files under $src"; exit 1; }
# One clang-format process for the whole tree; per file only to name the offenders.
if clang-format --style=file --dry-run --Werror "${files[@]}" >/dev/null 2>&1; then
  echo "format_check: ${#files[@]} files formatted"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "format_check: ${#bad[@]} of ${#files[@]} files are not clang-formatted (run clang-format -i on them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format_check: ${#files[@]} files formatted"
