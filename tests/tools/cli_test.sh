#!/usr/bin/env bash
# lagrsim simulate: no output on bad input, refuses to overwrite (the existing log untouched),
# --force replaces, a run killed or failing in the middle of writing leaves nothing that looks
# complete.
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
# The state of a folder: every file's path, size, modification time (ns) and content hash.
state() {
  (cd "$1" && find . -type f -printf '%p %s %T@\n' | sort &&
    find . -type f -print0 | sort -z | xargs -0 sha256sum)
}
"$bin" simulate "$short" --out "$tmp/run" >/dev/null 2>&1 || fail "simulate failed"
[ -f "$tmp/run/trial.yaml" ] && [ -f "$tmp/run/labels/intervals.csv" ] || fail "incomplete TrialLog"
files=$(find "$tmp/run" -type f | wc -l)
[ "$files" -ge 40 ] || fail "TrialLog with only $files files"
# A file a person added: a refused overwrite keeps it, --force (a new folder) drops it.
echo note > "$tmp/run/NOTE"
state "$tmp/run" > "$tmp/state_before"
sleep 0.05  # a rewrite would show a later mtime even on a coarse clock
"$bin" simulate "$short" --out "$tmp/run" >/dev/null 2>"$tmp/err" && fail "overwrote without --force"
grep -q "already exists" "$tmp/err" || fail "overwrite message: $(cat "$tmp/err")"
state "$tmp/run" > "$tmp/state_after"
cmp -s "$tmp/state_before" "$tmp/state_after" ||
  fail "a refused overwrite changed the log: $(diff "$tmp/state_before" "$tmp/state_after" | head -5)"
ls -A "$tmp" | grep -q '^\.run' && fail "a refused overwrite left a temporary folder"
"$bin" simulate "$short" --out "$tmp/run" --force >/dev/null 2>&1 || fail "--force failed"
[ -f "$tmp/run/trial.yaml" ] || fail "--force lost the log"
[ -e "$tmp/run/NOTE" ] && fail "--force kept the old folder's files"
old_mtime=$(grep '^./trial.yaml ' "$tmp/state_before" | cut -d' ' -f3)
[ -n "$old_mtime" ] || fail "no mtime recorded for trial.yaml"
new_mtime=$(find "$tmp/run/trial.yaml" -printf '%T@')  # the format state() records
[ "$new_mtime" != "$old_mtime" ] || fail "--force did not rewrite trial.yaml"
# The same scenario and seed: the replacement has the same bytes.
grep -v '^./NOTE \|  ./NOTE$' "$tmp/state_before" | awk 'NF == 2' > "$tmp/hash_before"
state "$tmp/run" | awk 'NF == 2' > "$tmp/hash_after"
cmp -s "$tmp/hash_before" "$tmp/hash_after" || fail "--force wrote other bytes for the same scenario"
ls -A "$tmp" | grep -q '^\.run' && fail "--force left a temporary or old folder"
"$bin" simulate "$short" --out "$tmp/seed9" --seed 9 >/dev/null 2>&1 || fail "--seed failed"
cmp -s "$tmp/run/truth/objects.csv" "$tmp/seed9/truth/objects.csv" && \
  cmp -s "$tmp/run/pose.csv" "$tmp/seed9/pose.csv" && fail "--seed changed nothing"

# Killed in the middle of writing the log: a file-size limit (ulimit -f, 1 KiB blocks) lets the
# small files through and kills the process (SIGXFSZ) at the first larger one. The destination
# never appears; the hidden temporary folder holds the part written (proof the kill came during
# the write, not before it).
( ulimit -f 2048; exec "$bin" simulate "$short" --out "$tmp/killed" ) >/dev/null 2>&1
rc=$?
[ $rc -eq $((128 + 25)) ] || fail "the size-limited run was not killed by SIGXFSZ (exit $rc)"
[ -e "$tmp/killed" ] && fail "a run killed while writing left $tmp/killed"
partial=$(ls -A "$tmp" | grep '^\.killed\.tmp-' | head -1)
[ -n "$partial" ] || fail "no temporary folder: the kill did not happen while writing"
written=$(find "$tmp/$partial" -type f | wc -l)
[ "$written" -ge 3 ] || fail "the kill came before the log was being written ($written files)"
rm -rf "${tmp:?}/$partial"
# The same limit with SIGXFSZ ignored: the write fails with EFBIG, the run exits non-zero naming
# the file, and removes its temporary folder.
( trap '' XFSZ; ulimit -f 2048; exec "$bin" simulate "$short" --out "$tmp/failed" ) \
  >/dev/null 2>"$tmp/err" && fail "a write beyond the file-size limit succeeded"
grep -q "error: cannot write .*File too large" "$tmp/err" ||
  fail "write-failure message: $(cat "$tmp/err")"
[ -e "$tmp/failed" ] && fail "a failed write left $tmp/failed"
ls -A "$tmp" | grep -q '^\.failed' && fail "a failed write left a temporary folder"

# validate: 0 for the thesis locales, non-zero for a bad file.
"$bin" validate "$src"/scenarios/locales/*.yaml >/dev/null || fail "validate rejected a thesis locale"
"$bin" validate "$src"/tests/data/bad/unknown_top_level_key.yaml >/dev/null 2>&1 && fail "validate accepted a bad file"
echo "cli behaviour ok"
