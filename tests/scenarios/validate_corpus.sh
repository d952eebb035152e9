#!/usr/bin/env bash
# Checks the `lagrsim validate` command line against the bad-input corpus and the locales:
#   validate_corpus.sh LAGRSIM BAD_DIR LOCALES_DIR
# Every BAD_DIR/NAME.yaml must make `lagrsim validate` exit non-zero and print exactly
# BAD_DIR/NAME.expected on stderr ({FILE} stands for the path given on the command line), and
# nothing on stdout. Every LOCALES_DIR/*.yaml must validate (exit 0). An empty LOCALES_DIR is fine.
set -uo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 LAGRSIM BAD_DIR LOCALES_DIR" >&2
  exit 2
fi
lagrsim=$1
bad_dir=$2
locales_dir=$3
shopt -s nullglob

failures=0
checked=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

bad_files=("$bad_dir"/*.yaml)
if [ ${#bad_files[@]} -eq 0 ]; then
  fail "no bad files in $bad_dir"
fi
for f in "${bad_files[@]}"; do
  expected="${f%.yaml}.expected"
  if [ ! -f "$expected" ]; then
    fail "$f has no $(basename "$expected")"
    continue
  fi
  "$lagrsim" validate "$f" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  checked=$((checked + 1))
  if [ $rc -eq 0 ]; then
    fail "$f: validate exited 0, expected a failure"
    continue
  fi
  if [ -s "$tmp/out" ]; then
    fail "$f: unexpected output on stdout:"
    cat "$tmp/out" >&2
  fi
  # Substitute {FILE} literally (the path may contain characters special to sed).
  F="$f" awk '{ s = $0; out = ""; while ((i = index(s, "{FILE}")) > 0) {
               out = out substr(s, 1, i - 1) ENVIRON["F"]; s = substr(s, i + 6) }
               print out s }' "$expected" >"$tmp/want"
  if ! cmp -s "$tmp/want" "$tmp/err"; then
    fail "$f: diagnostic differs (- expected, + actual):"
    diff -u "$tmp/want" "$tmp/err" | tail -n +3 >&2
  fi
done
for e in "$bad_dir"/*.expected; do
  [ -f "${e%.expected}.yaml" ] || fail "$e has no matching .yaml"
done

locale_files=()
if [ -d "$locales_dir" ]; then
  locale_files=("$locales_dir"/*.yaml)
fi
for f in "${locale_files[@]}"; do
  checked=$((checked + 1))
  if ! "$lagrsim" validate "$f" >"$tmp/out" 2>"$tmp/err"; then
    fail "$f: valid locale rejected:"
    cat "$tmp/err" >&2
  fi
done

echo "validate_corpus: ${#bad_files[@]} bad files, ${#locale_files[@]} locales, $failures failures"
[ $checked -gt 0 ] && [ $failures -eq 0 ]
