#!/usr/bin/env bash
# `lagrsim evaluate` end to end on tests/evaluate/tiny_eval.yaml (four 6 m locales with two IMU
# signals, proprioception only). Usage: evaluate_cli.sh LAGRSIM SOURCE_DIR WORK_DIR MODE
#   bad   the corpus tests/data/bad_evaluate/*.args: exit 1, the exact message, nothing written
#   pool  2 seeds x (default, nuisance-off) at --jobs 2 and --jobs 1: identical tables; a rerun
#         runs nothing; a unit with a damaged marker and one whose folder was removed are redone
#         (and only they), the tables equal again
set -uo pipefail
bin=$1 src=$2 work=$3 mode=$4
suite="$src/tests/evaluate/tiny_eval.yaml"
data="$src/tests/data/bad_evaluate"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# The "N units (S seeds), D done, R to run" line.
to_run() { sed -n 's/.* units (.*), \([0-9]*\) done, \([0-9]*\) to run on .*/\1 \2/p' "$1"; }

case $mode in
  bad)
    for f in "$data"/*.args; do
      n=$(basename "$f" .args)
      out="$work/$n"
      args=$(sed -e "s#{SUITE}#$suite#g" -e "s#{OUT}#$out#g" -e "s#{DATA}#$data#g" "$f")
      # shellcheck disable=SC2086
      "$bin" evaluate $args > /dev/null 2> "$work/$n.err" && fail "$n: accepted"
      want=$(sed -e "s#{DATA}#$data#g" "$data/$n.expected")
      [ "$(cat "$work/$n.err")" = "$want" ] || fail "$n: got
$(cat "$work/$n.err")
expected
$want"
      [ ! -e "$out" ] || fail "$n: something was written"
    done
    echo "bad: $(ls "$data"/*.args | wc -l) cases rejected with their messages"
    ;;
  pool)
    run() {  # OUT JOBS
      "$bin" evaluate "$suite" --out "$1" --seeds 2 --control nuisance-off --proprio-only \
        --jobs "$2" --threads 1 > "$1.out" 2> "$1.err"
    }
    run "$work/j2" 2 || fail "--jobs 2: $(tail -5 "$work/j2.err")"
    run "$work/j1" 1 || fail "--jobs 1: $(tail -5 "$work/j1.err")"
    for f in evaluation.md evaluation.csv evaluation_seeds.csv; do
      [ -s "$work/j2/$f" ] || fail "no $f"
      cmp -s "$work/j1/$f" "$work/j2/$f" || fail "$f differs between --jobs 1 and 2"
    done
    for u in default/seed001 default/seed002 nuisance-off/seed001 nuisance-off/seed002; do
      [ -s "$work/j2/$u/done.json" ] || fail "$u has no marker"
      [ -s "$work/j2/$u/selection/selection.csv" ] || fail "$u has no selection"
      [ -s "$work/j2/$u/proprio/proprio_metrics.csv" ] || fail "$u has no proprio experiment"
    done
    grep -q '^| selection.best.min_of_min | 0.88 |' "$work/j2/evaluation.md" || fail "no thesis column"
    grep -q '^default,proprio.recall.mean,"0.81",2,' "$work/j2/evaluation.csv" || fail "no proprio row"
    grep -q '^nuisance-off,selection.best.min_of_min,"0.88",2,' "$work/j2/evaluation.csv" \
      || fail "no control row"
    # Seeds differ: the seed-2 world is a new draw (scenario seed + 1000).
    grep -q '^seed: 1031$' "$work/j2/default/seed002/logs/train_a/truth/scenario.yaml" \
      || fail "seed 2 did not simulate train_a with seed 1031"
    grep -Eq 'wind_mps: 0(\.0)?$' "$work/j2/nuisance-off/seed001/logs/train_a/truth/scenario.yaml" \
      || fail "the control kept the wind"
    # A rerun runs nothing.
    cp "$work/j2/evaluation.csv" "$work/ref.csv"
    run "$work/j2" 2 || fail "rerun"
    [ "$(to_run "$work/j2.err")" = "4 0" ] || fail "rerun ran units: $(cat "$work/j2.err")"
    cmp -s "$work/j2/evaluation.csv" "$work/ref.csv" || fail "rerun changed the table"
    # A damaged marker and a removed unit are redone, only they.
    echo garbage > "$work/j2/default/seed002/done.json"
    rm -rf "$work/j2/nuisance-off/seed001"
    run "$work/j2" 2 || fail "resume"
    [ "$(to_run "$work/j2.err")" = "2 2" ] || fail "resume: $(cat "$work/j2.err")"
    grep -q 'redoing default/seed002: ' "$work/j2.err" || fail "the damaged unit was not named"
    cmp -s "$work/j2/evaluation.csv" "$work/ref.csv" || fail "resumed table differs"
    cmp -s "$work/j2/evaluation.md" "$work/j1/evaluation.md" || fail "resumed markdown differs"
    echo "pool: --jobs 1 and 2 identical; rerun ran nothing; resume redid 2 units"
    ;;
  *) fail "unknown mode $mode" ;;
esac
