#!/usr/bin/env bash
# Checks the `lagrsim validate` command line against the bad-input corpus and the locales:
#   validate_corpus.sh LAGRSIM BAD_DIR LOCALES_DIR
# Every BAD_DIR/NAME.yaml must make `lagrsim validate NAME.yaml` exit non-zero, print nothing on
# stdout and print exactly BAD_DIR/NAME.expected on stderr ({FILE} stands for the path given on
# the command line). Every LOCALES_DIR/*.yaml must validate (exit 0); an empty or missing
# LOCALES_DIR is fine. Files are checked one per run of lagrsim, several runs at a time.
set -uo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 LAGRSIM BAD_DIR LOCALES_DIR" >&2
  exit 2
fi
lagrsim=$1
bad_dir=$2
locales_dir=$3
shopt -s nullglob

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

bad_files=("$bad_dir"/*.yaml)
locale_files=()
[ -d "$locales_dir" ] && locale_files=("$locales_dir"/*.yaml)
[ ${#bad_files[@]} -gt 0 ] || fail "no bad files in $bad_dir"

# Run lagrsim on every file, up to one run per core at a time; results go to $tmp/N.*.
all_files=("${bad_files[@]}" "${locale_files[@]}")
jobs_max=$(nproc 2>/dev/null || echo 2)
for i in "${!all_files[@]}"; do
  (
    "$lagrsim" validate "${all_files[$i]}" >"$tmp/$i.out" 2>"$tmp/$i.err"
    echo $? >"$tmp/$i.rc"
  ) &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
done
wait

for i in "${!bad_files[@]}"; do
  f=${bad_files[$i]}
  expected="${f%.yaml}.expected"
  if [ ! -f "$expected" ]; then
    fail "$f has no $(basename "$expected")"
    continue
  fi
  if [ "$(cat "$tmp/$i.rc")" -eq 0 ]; then
    fail "$f: validate exited 0, expected a failure"
    continue
  fi
  if [ -s "$tmp/$i.out" ]; then
    fail "$f: unexpected output on stdout:"
    cat "$tmp/$i.out" >&2
  fi
  # Substitute {FILE} literally (the path may contain characters special to sed).
  F="$f" awk '{ s = $0; out = ""; while ((i = index(s, "{FILE}")) > 0) {
               out = out substr(s, 1, i - 1) ENVIRON["F"]; s = substr(s, i + 6) }
               print out s }' "$expected" >"$tmp/want"
  if ! cmp -s "$tmp/want" "$tmp/$i.err"; then
    fail "$f: diagnostic differs (- expected, + actual):"
    diff -u "$tmp/want" "$tmp/$i.err" | tail -n +3 >&2
  fi
done
for e in "$bad_dir"/*.expected; do
  [ -f "${e%.expected}.yaml" ] || fail "$e has no matching .yaml"
done

for j in "${!locale_files[@]}"; do
  i=$((j + ${#bad_files[@]}))
  if [ "$(cat "$tmp/$i.rc")" -ne 0 ]; then
    fail "${locale_files[$j]}: valid locale rejected:"
    cat "$tmp/$i.err" >&2
  fi
done

echo "validate_corpus: ${#bad_files[@]} bad files, ${#locale_files[@]} locales, $failures failures"
[ $failures -eq 0 ]
