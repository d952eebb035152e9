#!/usr/bin/env bash
# `lagrsim import borealtc` and `lagrsim experiment proprio` (proprio.protocol) on the committed
# excerpt: the logs appear, a bad copy exits non-zero naming the file and writes nothing, and a
# reduced grouped-by-run suite runs through the same command as simulated logs.
# Usage: import_cli_test.sh LAGRSIM SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" import borealtc "$src/tests/data/borealtc_excerpt" --out "$tmp/logs" > "$tmp/import.out"
grep -q "imported 10 runs" "$tmp/import.out" || fail "import summary: $(cat "$tmp/import.out")"
[ -f "$tmp/logs/snow-16/trial.yaml" ] || fail "no snow-16 log"
[ ! -e "$tmp/logs/snow-16/truth" ] || fail "an imported log has truth/"
"$bin" import borealtc "$src/tests/data/borealtc_excerpt" --out "$tmp/logs" 2> /dev/null &&
  fail "an existing output folder was replaced without --force"

cp -r "$src/tests/data/borealtc_excerpt" "$tmp/bad"
cp "$src/tests/importers/bad_csv/nan_value.imu.csv" "$tmp/bad/ASPHALT/imu_03.csv"
if "$bin" import borealtc "$tmp/bad" --out "$tmp/bad_logs" 2> "$tmp/bad.err"; then
  fail "a NaN was imported"
fi
grep -q "bad/ASPHALT/imu_03.csv:3:14: error: column 'wz'" "$tmp/bad.err" || fail "$(cat "$tmp/bad.err")"
[ ! -e "$tmp/bad_logs" ] || fail "a failed import left $tmp/bad_logs"

{
  echo "name: excerpt-grouped"
  echo "locales:"
  for d in "$tmp"/logs/*/; do
    n=$(basename "$d")
    echo "  - {name: $n, log: logs/$n, role: train}"
  done
  echo "pipeline: {features: gianna+shape, overlap: 0.8}"
  echo "classifier: {folds: 2, log2_c: [1, 5], log2_gamma: [-3, -1]}"
  echo "proprio: {sensors: [imu-az, imu-wx, cur-left, cur-right], window_s: 2.0, mode_filter: 1,"
  echo "          protocol: grouped-locales, folds: 5}"
} > "$tmp/suite.yaml"
"$bin" experiment proprio "$tmp/suite.yaml" --out "$tmp/exp" --threads 2 > "$tmp/exp.out" 2> "$tmp/exp.err" ||
  fail "experiment: $(cat "$tmp/exp.err")"
grep -q "protocol grouped-locales" "$tmp/exp/report.md" || fail "no report"
[ "$(head -1 "$tmp/exp/confusion.csv")" = "predicted,asphalt,flooring,ice,sandy-loam,snow" ] ||
  fail "confusion.csv header: $(head -1 "$tmp/exp/confusion.csv")"
echo "import and experiment CLI OK"
