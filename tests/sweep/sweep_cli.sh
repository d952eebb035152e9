#!/usr/bin/env bash
# `lagrsim sweep` end to end on tests/sweep/tiny_sweep.yaml (12 points, about a second of
# simulation each). Usage: sweep_cli.sh LAGRSIM SOURCE_DIR WORK_DIR MODE
#   bad     bad specs of tests/data/bad_sweep: exit 1, file:line:col, nothing written
#   pool    --jobs 2 and --jobs 1 write the same results; a rerun runs nothing, a rebuilt simulator
#           redoes every point; a sweep killed
#           (SIGKILL to its process group) half way is finished by a rerun that runs only the
#           points without a valid marker
#   faults  a point SIGKILLed mid-run, a point whose files hit RLIMIT_FSIZE mid-write, a point
#           that fails, then a half-written, a garbage and a mismatched marker: each reported by
#           name, none looks done, no results; the rerun redoes exactly those and matches
#   slurm   a one-node Slurm on loopback (slurm_cluster.sh): the sweep through Slurm equals the
#           pool byte for byte (time per point of each printed); --dry-run prints the scripts;
#           a failing task is reported by name and a rerun through Slurm redoes only it
set -uo pipefail
bin=$1 src=$2 work=$3 mode=$4
spec="$src/tests/sweep/tiny_sweep.yaml"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
markers() { find "$1/points" -name done.json 2>/dev/null | wc -l; }
# The "N done, M to run" line of a sweep's stderr.
to_run() { sed -n 's/.* points, \([0-9]*\) done, \([0-9]*\) to run$/\1 \2/p' "$1"; }

run_pool() {  # OUT JOBS [env...]: a pool sweep, stderr in OUT.err, stdout in OUT.out
  local out=$1 jobs=$2
  shift 2
  env "$@" "$bin" sweep "$spec" --out "$out" --jobs "$jobs" > "$out.out" 2> "$out.err"
}

case $mode in
  bad)
    for f in "$src"/tests/data/bad_sweep/*.yaml; do
      n=$(basename "$f" .yaml)
      "$bin" sweep "$f" --out "$work/$n" 2> "$work/$n.err" && fail "$n: accepted"
      want=$(sed "s#{FILE}#$f#g" "$src/tests/data/bad_sweep/$n.expected")
      [ "$(cat "$work/$n.err")" = "$want" ] || fail "$n: got
$(cat "$work/$n.err")
expected
$want"
      [ ! -e "$work/$n" ] || fail "$n: something was written"
    done
    ;;
  pool)
    run_pool "$work/j2" 2 || fail "jobs 2: $(cat "$work/j2.err")"
    run_pool "$work/j1" 1 || fail "jobs 1: $(cat "$work/j1.err")"
    cat "$work/j2.out" "$work/j1.out"
    [ "$(wc -l < "$work/j2/results.csv")" -eq 13 ] || fail "results.csv has not 12 rows"
    cmp "$work/j1/results.csv" "$work/j2/results.csv" || fail "results.csv differs between --jobs 1 and 2"
    cmp "$work/j1/results.md" "$work/j2/results.md" || fail "results.md differs between --jobs 1 and 2"
    run_pool "$work/j2" 2 || fail "rerun failed"
    [ "$(to_run "$work/j2.err")" = "12 0" ] || fail "the rerun ran points: $(cat "$work/j2.err")"
    # A rebuilt simulator (here the same binary under another path: another identity) redoes every
    # point, and its results are the same.
    cp "$bin" "$work/lagrsim-rebuilt"
    bin="$work/lagrsim-rebuilt" run_pool "$work/j2" 2 || fail "rebuilt: $(cat "$work/j2.err")"
    [ "$(to_run "$work/j2.err")" = "0 12" ] || fail "a rebuilt simulator reused points: $(cat "$work/j2.err")"
    grep -q "redoing p000: its spec changed" "$work/j2.err" || fail "no 'spec changed' report: $(cat "$work/j2.err")"
    cmp "$work/j1/results.csv" "$work/j2/results.csv" || fail "results.csv differs after the rebuild"
    # Killed half way: the whole process group, parent and children, with SIGKILL.
    setsid "$bin" sweep "$spec" --out "$work/k" --jobs 2 > /dev/null 2>&1 &
    pid=$!
    for _ in $(seq 600); do [ "$(markers "$work/k")" -ge 5 ] && break; sleep 0.1; done
    kill -9 -- -"$pid"
    wait "$pid" 2>/dev/null
    done_before=$(markers "$work/k")
    [ "$done_before" -ge 5 ] && [ "$done_before" -lt 12 ] || fail "killed with $done_before points done"
    [ ! -e "$work/k/results.csv" ] || fail "a killed sweep left results.csv"
    stamps=$(find "$work/k/points" -name done.json -printf '%p %T@\n' | sort)
    run_pool "$work/k" 2 || fail "resume failed: $(cat "$work/k.err")"
    [ "$(to_run "$work/k.err")" = "$done_before $((12 - done_before))" ] ||
      fail "the resume did not run exactly the $((12 - done_before)) missing points: $(cat "$work/k.err")"
    for line in $(echo "$stamps" | tr ' ' ':'); do
      f=${line%%:*}
      [ "$(find "$f" -printf '%p:%T@')" = "$line" ] || fail "$f was rewritten"
    done
    cmp "$work/k/results.csv" "$work/j2/results.csv" || fail "the resumed sweep differs"
    echo "killed with $done_before of 12 done; the rerun ran $((12 - done_before))"
    ;;
  faults)
    run_pool "$work/ref" 2 || fail "reference: $(cat "$work/ref.err")"
    run_pool "$work/f" 2 LAGRSIM_SWEEP_FAULT=kill:p002,fsize:p007:30000,fail:p005 &&
      fail "a sweep with failing points exited 0"
    cat "$work/f.err" | grep -v '^\['
    grep -q 'point p002 failed: killed by signal 9' "$work/f.err" || fail "p002 (SIGKILL) not reported"
    grep -q 'point p007 failed: exit 1: .*File too large' "$work/f.err" || fail "p007 (file size) not reported"
    grep -q 'point p005 failed: exit 1: fault injected' "$work/f.err" || fail "p005 (failure) not reported"
    for p in p002 p005 p007; do [ ! -e "$work/f/points/$p/done.json" ] || fail "$p looks done"; done
    [ "$(markers "$work/f")" -eq 9 ] || fail "not 9 points done"
    [ ! -e "$work/f/results.csv" ] && [ ! -e "$work/f/results.md" ] || fail "results written"
    # Cache entries damaged after the fact: half a marker, garbage, a result that changed.
    m="$work/f/points/p001/done.json"
    head -c $(($(wc -c < "$m") / 2)) "$m" > "$m.half" && mv "$m.half" "$m"
    echo garbage > "$work/f/points/p003/done.json"
    sed -i '1s/.*/stops\t99/' "$work/f/points/p004/result.txt"
    run_pool "$work/f" 2 || fail "rerun: $(cat "$work/f.err")"
    grep -v '^\[' "$work/f.err"
    got=$(sed -n 's/^sweep: redoing \(p[0-9]*\):.*/\1/p' "$work/f.err" | tr '\n' ' ')
    [ "$got" = "p001 p002 p003 p004 p005 p007 " ] || fail "redid '$got'"
    [ "$(to_run "$work/f.err")" = "6 6" ] || fail "did not run exactly 6 points"
    cmp "$work/f/results.csv" "$work/ref/results.csv" || fail "results differ after the faults"
    ;;
  slurm)
    source "$src/tests/sweep/slurm_cluster.sh"
    missing=$(slurm_binaries_missing)
    if [ -n "$missing" ]; then
      echo "SKIP: Slurm binaries missing ($missing); tools/setup.sh installs slurm-wlm and munge"
      exit 0
    fi
    [ "$(id -u)" -eq 0 ] || { echo "SKIP: starting munged and slurmd needs root"; exit 0; }
    # Every daemon started is stopped, and its folder removed, however the test ends.
    trap 'slurm_stop; rm -rf "$work/cluster"' EXIT
    trap 'exit 1' INT TERM
    slurm_start "$work/cluster" || fail "could not start Slurm"
    run_pool "$work/pool" 2 || fail "pool: $(cat "$work/pool.err")"
    "$bin" sweep "$spec" --out "$work/dry" --slurm --dry-run > "$work/dry.out" || fail "dry run"
    grep -q '^#SBATCH --array=0-11$' "$work/dry.out" || fail "no array line in the dry run"
    grep -q 'sweep-point .* --index "$SLURM_ARRAY_TASK_ID"' "$work/dry.out" || fail "no task line"
    grep -q '^#SBATCH --dependency=afterok:<arrayjob>$' "$work/dry.out" || fail "no dependency"
    [ ! -e "$work/dry" ] || fail "the dry run wrote something"
    "$bin" sweep "$spec" --out "$work/slurm" --slurm --jobs 2 > "$work/slurm.out" 2> "$work/slurm.err" ||
      fail "slurm: $(cat "$work/slurm.err")"
    cmp "$work/slurm/results.csv" "$work/pool/results.csv" || fail "results.csv: Slurm differs from the pool"
    cmp "$work/slurm/results.md" "$work/pool/results.md" || fail "results.md: Slurm differs from the pool"
    grep '^pool:' "$work/pool.out"
    grep '^slurm:' "$work/slurm.out"
    pw=$(sed -n 's/^pool: 12 points in \([0-9.]*\) s.*/\1/p' "$work/pool.out")
    sw=$(sed -n 's/^slurm: 12 points in \([0-9.]*\) s.*/\1/p' "$work/slurm.out")
    echo "Slurm minus pool, same run: $(awk -v s="$sw" -v p="$pw" 'BEGIN { printf "%.3f", (s - p) / 12 }') s wall per point"
    # A task that fails: reported by name, the merge cancelled, nothing merged; the rerun through
    # Slurm runs only that point.
    LAGRSIM_SWEEP_FAULT=fail:p004 "$bin" sweep "$spec" --out "$work/sf" --slurm --jobs 2 \
      > "$work/sf.out" 2> "$work/sf.err" && fail "a failing task exited 0"
    grep -v '^\[' "$work/sf.err"
    grep -q 'slurm task [0-9]*_4: FAILED' "$work/sf.err" || fail "the failed task not reported"
    grep -q 'point p004 not done: failed: fault injected' "$work/sf.err" || fail "p004 not named"
    [ ! -e "$work/sf/results.csv" ] && [ ! -e "$work/sf/points/p004/done.json" ] || fail "looks complete"
    "$bin" sweep "$spec" --out "$work/sf" --slurm --jobs 2 > "$work/sf.out" 2> "$work/sf.err" ||
      fail "slurm rerun: $(cat "$work/sf.err")"
    [ "$(to_run "$work/sf.err")" = "11 1" ] || fail "the rerun did not run only p004: $(cat "$work/sf.err")"
    grep -q '#SBATCH --array=4$' "$work/sf/slurm/array.sh" || fail "the rerun's array is not just 4"
    cmp "$work/sf/results.csv" "$work/pool/results.csv" || fail "the rerun's results differ"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "ok: $mode"
