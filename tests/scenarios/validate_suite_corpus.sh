#!/usr/bin/env bash
# Checks the `lagrsim validate` command line against the bad-suite corpus and the bundled suites:
#   validate_suite_corpus.sh LAGRSIM BAD_SUITES_DIR SUITES_DIR
# Every BAD_SUITES_DIR/NAME.scenario.yaml (a scenario naming the suite NAME.yaml beside it) must
# make `lagrsim validate` exit non-zero, print nothing on stdout and print exactly
# BAD_SUITES_DIR/NAME.expected on stderr, where {SCENARIO} stands for the scenario's path,
# {FILE} for NAME.yaml beside it and {SUITES} for SUITES_DIR. Every other file of the corpus
# must belong to a case. Every SUITES_DIR/*.yaml, named by a minimal scenario, must validate.
set -uo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 LAGRSIM BAD_SUITES_DIR SUITES_DIR" >&2
  exit 2
fi
lagrsim=$1
# Absolute and without "." or ".." parts, as the loader writes the suite paths it resolves.
bad_dir=$(cd "$2" && pwd) || exit 2
suites_dir=$(cd "$3" && pwd) || exit 2
shopt -s nullglob

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

cases=("$bad_dir"/*.scenario.yaml)
[ ${#cases[@]} -gt 0 ] || fail "no cases in $bad_dir"
suites=("$suites_dir"/*.yaml)
[ ${#suites[@]} -gt 0 ] || fail "no suites in $suites_dir"
good=()
for j in "${!suites[@]}"; do
  printf 'suite: %s\nlocale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}\n' \
    "${suites[$j]}" >"$tmp/good$j.yaml"
  good+=("$tmp/good$j.yaml")
done

# Run lagrsim on every file, up to one run per core at a time; results go to $tmp/N.*.
all_files=("${cases[@]}" "${good[@]}")
jobs_max=$(nproc 2>/dev/null || echo 2)
for i in "${!all_files[@]}"; do
  (
    "$lagrsim" validate "${all_files[$i]}" >"$tmp/$i.out" 2>"$tmp/$i.err"
    echo $? >"$tmp/$i.rc"
  ) &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n; done
done
wait

for i in "${!cases[@]}"; do
  f=${cases[$i]}
  base=${f%.scenario.yaml}
  expected="$base.expected"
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
  # Substitute the placeholders literally (paths may contain characters special to sed).
  S="$f" F="$base.yaml" D="$suites_dir" awk '
    function sub_all(s, key, val,   out, i) {
      out = ""
      while ((i = index(s, key)) > 0) { out = out substr(s, 1, i - 1) val; s = substr(s, i + length(key)) }
      return out s
    }
    { s = sub_all($0, "{SCENARIO}", ENVIRON["S"]); s = sub_all(s, "{FILE}", ENVIRON["F"])
      print sub_all(s, "{SUITES}", ENVIRON["D"]) }' "$expected" >"$tmp/want"
  if ! cmp -s "$tmp/want" "$tmp/$i.err"; then
    fail "$f: diagnostic differs (- expected, + actual):"
    diff -u "$tmp/want" "$tmp/$i.err" | tail -n +3 >&2
  fi
done
for e in "$bad_dir"/*; do
  case $e in
    *.scenario.yaml) ;;
    *.yaml | *.expected) [ -f "${e%.*}.scenario.yaml" ] || fail "$e belongs to no case" ;;
    *) fail "$e: unexpected file in the corpus" ;;
  esac
done

for j in "${!suites[@]}"; do
  i=$((j + ${#cases[@]}))
  if [ "$(cat "$tmp/$i.rc")" -ne 0 ]; then
    fail "${suites[$j]}: bundled suite rejected:"
    cat "$tmp/$i.err" >&2
  fi
done

echo "validate_suite_corpus: ${#cases[@]} cases, ${#suites[@]} bundled suites, $failures failures"
[ $failures -eq 0 ]
