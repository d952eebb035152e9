#!/usr/bin/env bash
# lagrsim simulate: no output on bad input, refuses to overwrite, --force replaces, an
# interrupted run leaves nothing that looks complete.
set -u
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
short="$tmp/short.yaml"
cat > "$short" <<'Y'
seed: 5
locale:
  id: short
  path_length_m: 4
  ground: [{class: grass}]
  above_ground: {class: treeBig}
  terrain: {behind_m: 2, half_width_m: 5}
Y

# Every bad scenario: non-zero exit, a diagnostic with file:line:col, no output folder.
for f in "$src"/tests/data/bad/*.yaml; do
  out="$tmp/bad_out"
  "$bin" simulate "$f" --out "$out" >/dev/null 2>"$tmp/err" && fail "accepted $f"
  [ -e "$out" ] && fail "created an output folder for $f"
  grep -q "error:" "$tmp/err" || fail "no diagnostic for $f"
  ls -A "$tmp" | grep -q '^\.bad_out' && fail "left a temporary folder for $f"
done
"$bin" simulate "$tmp/missing.yaml" --out "$tmp/m" 2>"$tmp/err" && fail "accepted a missing file"
grep -q "missing.yaml: error: cannot open file" "$tmp/err" || fail "missing-file message: $(cat "$tmp/err")"
[ -e "$tmp/m" ] && fail "created output for a missing file"

# A good run, then a refused overwrite, then --force.
"$bin" simulate "$short" --out "$tmp/run" >/dev/null 2>&1 || fail "simulate failed"
[ -f "$tmp/run/trial.yaml" ] && [ -f "$tmp/run/labels/intervals.csv" ] || fail "incomplete TrialLog"
before=$(stat -c %Y "$tmp/run/trial.yaml")
"$bin" simulate "$short" --out "$tmp/run" >/dev/null 2>"$tmp/err" && fail "overwrote without --force"
grep -q "already exists" "$tmp/err" || fail "overwrite message: $(cat "$tmp/err")"
"$bin" simulate "$short" --out "$tmp/run" --force >/dev/null 2>&1 || fail "--force failed"
[ -f "$tmp/run/trial.yaml" ] || fail "--force lost the log"
"$bin" simulate "$short" --out "$tmp/seed9" --seed 9 >/dev/null 2>&1 || fail "--seed failed"
cmp -s "$tmp/run/truth/objects.csv" "$tmp/seed9/truth/objects.csv" && \
  cmp -s "$tmp/run/pose.csv" "$tmp/seed9/pose.csv" && fail "--seed changed nothing"

# Killed mid-run: the destination never appears.
"$bin" simulate "$src/scenarios/locales/sea2-11.yaml" --out "$tmp/killed" >/dev/null 2>&1 &
pid=$!
sleep 0.3
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
[ -e "$tmp/killed" ] && fail "an interrupted run left $tmp/killed"

# validate: 0 for the thesis locales, non-zero for a bad file.
"$bin" validate "$src"/scenarios/locales/*.yaml >/dev/null || fail "validate rejected a thesis locale"
"$bin" validate "$src"/tests/data/bad/unknown_top_level_key.yaml >/dev/null 2>&1 && fail "validate accepted a bad file"
echo "cli behaviour ok"
