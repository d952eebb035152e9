#!/usr/bin/env bash
# lagrsim select-sensors and experiment proprio end to end on simulated locales (proprioception
# only, a reduced selection): outputs complete, ranked, identical at 1 and 2 threads, atomic, and
# bad suites rejected; the vision experiments refuse these logs without cameras. Usage: experiment_cli_test.sh LAGRSIM SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Five thesis locales, proprioception only, simulated once and named by log.
for l in sea2-11 wood1-7 bush4-1 tree2-1 veg2-1 bramble1-1; do
  "$bin" simulate "$src/scenarios/locales/$l.yaml" --out "$work/logs/$l" --no-extero > /dev/null 2>&1 \
    || fail "simulating $l"
  [ ! -e "$work/logs/$l/lidar" ] || fail "--no-extero still wrote a lidar folder"
done
cat > "$work/suite.yaml" <<YAML
name: cli-test
seed: 3
locales:
  - {name: sea2-11, log: logs/sea2-11, role: train}
  - {name: wood1-7, log: logs/wood1-7, role: train}
  - {name: bush4-1, log: logs/bush4-1, role: train}
  - {name: tree2-1, log: logs/tree2-1, role: train}
  - {name: veg2-1, log: logs/veg2-1, role: validation}
  - {name: bramble1-1, log: logs/bramble1-1, role: test}
classifier: {log2_c: [1, 5], log2_gamma: [-3, 0]}
selection: {window_s: [0.2], max_sensors: 1, top: 5}
proprio: {sensors: [], window_s: 0.2, mode_filter: 5}
YAML
"$bin" validate --experiment "$work/suite.yaml" > /dev/null || fail "the test suite does not validate"

"$bin" select-sensors "$work/suite.yaml" --out "$work/sel1" --threads 1 > "$work/sel1.txt" 2> /dev/null \
  || fail "select-sensors (1 thread)"
"$bin" select-sensors "$work/suite.yaml" --out "$work/sel2" --threads 2 > /dev/null 2>&1 || fail "select-sensors (2 threads)"
for f in selection.csv selection.md winner.yaml winner_confusion.csv winner_metrics.csv winner.md \
         winner_confusion.png baseline_confusion.csv baseline_confusion.png winner_model.yaml; do
  [ -s "$work/sel1/$f" ] || fail "select-sensors did not write $f"
done
cmp -s "$work/sel1/winner_model.yaml" "$work/sel2/winner_model.yaml" || fail "winner model differs between thread counts"
cmp -s "$work/sel1/selection.csv" "$work/sel2/selection.csv" || fail "selection differs between 1 and 2 threads"
cmp -s "$work/sel1/winner_confusion.png" "$work/sel2/winner_confusion.png" || fail "winner figure differs between thread counts"
# 19 single sensors, ranked by min of min (descending), every value in [0, 1].
[ "$(tail -n +2 "$work/sel1/selection.csv" | wc -l)" = 19 ] || fail "expected 19 runs"
tail -n +2 "$work/sel1/selection.csv" | awk -F, 'NR > 1 && $4 > prev + 1e-12 {exit 1} {prev = $4} $4 < 0 || $4 > 1 {exit 1}' \
  || fail "selection.csv is not ranked by min of min"
grep -q "snowball" "$work/sel1/selection.md" || fail "the baseline row is missing from selection.md"
# An existing output is refused without --force.
if "$bin" select-sensors "$work/suite.yaml" --out "$work/sel1" > /dev/null 2>&1; then fail "overwrote without --force"; fi

"$bin" experiment proprio "$work/suite.yaml" --out "$work/prop" --selection "$work/sel1" > /dev/null 2>&1 \
  || fail "experiment proprio"
for f in report.md proprio_confusion.csv proprio_metrics.csv proprio_confusion.png proprio_unfiltered_metrics.csv \
         model.yaml path_predictions.csv proprio_by_move_metrics.csv; do
  [ -s "$work/prop/$f" ] || fail "experiment proprio did not write $f"
done
# The experiment tests the selection's own model (thesis §5.6.2), it does not retrain.
cmp -s "$work/prop/model.yaml" "$work/sel1/winner_model.yaml" || fail "proprio did not test the selection's model"
grep -q "^format: lagrsim-dag-classifier" "$work/prop/model.yaml" || fail "model.yaml is not a classifier"
# The test locale's classes inside the path are evaluated: grass-leaves, pavement, bramble.
for c in grass-leaves pavement bramble; do
  grep -q "^$c," "$work/prop/proprio_metrics.csv" || fail "class $c missing from the proprio metrics"
done
# Without sensors and without --selection the experiment says what is missing and writes nothing.
if "$bin" experiment proprio "$work/suite.yaml" --out "$work/prop2" > "$work/err.txt" 2>&1; then fail "ran without sensors"; fi
grep -q "proprio.sensors is empty" "$work/err.txt" || fail "unclear message: $(cat "$work/err.txt")"
[ ! -e "$work/prop2" ] || fail "a failed experiment left an output folder"
# A suite naming a missing log fails before anything runs.
sed 's#logs/veg2-1#logs/nope#' "$work/suite.yaml" > "$work/bad.yaml"
if "$bin" select-sensors "$work/bad.yaml" --out "$work/sel3" > "$work/err.txt" 2>&1; then fail "accepted a missing log"; fi
grep -q "locales\[4\].log: TrialLog directory 'logs/nope' not found" "$work/err.txt" || fail "unclear message: $(cat "$work/err.txt")"
[ ! -e "$work/sel3" ] || fail "a failed selection left an output folder"
# The vision experiments need the lidar and the cameras: on these logs they say so, naming the
# log's trial.yaml, and write nothing.
for e in ceiling all; do
  if "$bin" experiment $e "$work/suite.yaml" --out "$work/vis" > "$work/err.txt" 2>&1; then fail "experiment $e ran without cameras"; fi
  grep -q "logs/[a-z0-9-]*/trial.yaml: error: the log has no lidar or cameras" "$work/err.txt" \
    || fail "unclear message: $(cat "$work/err.txt")"
  [ ! -e "$work/vis" ] || fail "a failed experiment $e left an output folder"
done

# A regression suite bounding the same experiment (regress/experiment_metrics.h): it reruns the
# selection and the proprio experiment with the winner's model, and measures what the two
# commands above wrote (checked against their CSVs, an independent path). The bounds are
# tripwires well above chance (1/7 per class), not today's values; one deliberately broken bound
# must fail with a JUnit <failure>.
cat > "$work/regress.yaml" <<YAML
name: cli-experiment
cases:
  - name: reduced
    experiment: suite.yaml
    expect:
      - {metric: selection.min_of_min, min: 0.3}
      - {metric: selection.winner, one_of: [placeholder]}
      - {metric: proprio.mean_recall, min: 0.3}
      - {metric: proprio.recall.bramble, min: 0, max: 1}
      - {metric: proprio.min_of_min, min: 0, max: 1}
      - {metric: proprio.by_move.min_of_min, min: 0, max: 1}
      - {metric: proprio.recall.pavement, min: 1.01}
YAML
winner=$(awk -F, 'NR == 2 {gsub(/\+/, ", ", $2); printf "%s %.2f s", $2, $3}' "$work/sel1/selection.csv")
sed -i "s/placeholder/\"$winner\"/" "$work/regress.yaml"
if "$bin" regress "$work/regress.yaml" --out "$work/reg" > "$work/reg.txt" 2> "$work/reg.err"; then
  fail "a broken experiment bound passed"
fi
grep -q '6 of 7 checks passed, 1 failed' "$work/reg.txt" || fail "regress: $(cat "$work/reg.txt" "$work/reg.err")"
grep -qF '| proprio.recall.pavement | >= 1.01 |' "$work/reg.txt" || fail "no row for the broken bound"
grep -q '<failure message="expected &gt;= 1.01' "$work/reg/junit.xml" || fail "no JUnit failure for the broken bound"
measured() { grep -F "| $1 |" "$work/reg.txt" | awk -F'|' '{gsub(/ /, "", $7); print $7}'; }
close() { awk -v a="$1" -v b="$2" 'BEGIN {d = a - b; if (d < 0) d = -d; exit !(d < 1e-3)}'; }
close "$(measured selection.min_of_min)" "$(awk -F, 'NR == 2 {print $4}' "$work/sel1/selection.csv")" \
  || fail "selection.min_of_min $(measured selection.min_of_min) is not selection.csv's top row"
close "$(measured proprio.recall.bramble)" "$(awk -F, '$1 == "bramble" {print $4}' "$work/prop/proprio_metrics.csv")" \
  || fail "proprio.recall.bramble $(measured proprio.recall.bramble) is not proprio_metrics.csv's"
close "$(measured proprio.mean_recall)" "$(awk -F, '$1 == "mean" {print $4}' "$work/prop/proprio_metrics.csv")" \
  || fail "proprio.mean_recall $(measured proprio.mean_recall) is not proprio_metrics.csv's"
echo "ok"
