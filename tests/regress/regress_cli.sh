#!/usr/bin/env bash
# `lagrsim regress` end to end. Usage: regress_cli.sh LAGRSIM SOURCE_DIR WORK_DIR MODE
#   broken  a broken expectation: exit 1, the row marked FAIL, a JUnit <failure> with the diff
#   bad     a bad spec: exit 1, file:line:col on stderr, nothing written
#   ci      scenarios/regression/ci.yaml passes at 2 threads, and 1 thread writes the same
#           report.md and junit.xml
#   thesis  scenarios/regression/thesis.yaml passes (slow)
set -uo pipefail
bin=$1 src=$2 work=$3 mode=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
case $mode in
  broken)
    "$bin" regress "$src/tests/regress/broken_log_suite.yaml" --out "$work/out" > "$work/stdout" 2> "$work/stderr"
    rc=$?
    cat "$work/stdout"
    [ $rc -eq 1 ] || fail "exit code $rc, expected 1"
    grep -qF '| broken | handmade | 0 | stops | >= 5 | 2 | **FAIL** |' "$work/stdout" || fail "no marked row"
    grep -qF '2 of 3 checks passed, 1 failed' "$work/stdout" || fail "no summary line"
    grep -qF '<failure message="expected &gt;= 5, measured 2"' "$work/out/junit.xml" || fail "no JUnit failure"
    grep -qF 'expected >= 5, measured 2' "$work/out/report.md" || fail "no failure in report.md"
    ;;
  bad)
    "$bin" regress "$src/tests/data/bad_regress/unknown_metric.yaml" --out "$work/out" 2> "$work/stderr"
    rc=$?
    cat "$work/stderr"
    [ $rc -eq 1 ] || fail "exit code $rc, expected 1"
    grep -qE 'unknown_metric.yaml:7:10: error: cases\[0\]\.expect\[1\]\.metric: unknown metric' "$work/stderr" || fail "no file:line:col"
    [ ! -e "$work/out" ] || fail "something was written"
    ;;
  ci|thesis)
    suite="$src/scenarios/regression/$mode.yaml"
    "$bin" regress "$suite" --out "$work/t2" --threads 2 || fail "$mode suite failed at 2 threads"
    if [ "$mode" = ci ]; then
      "$bin" regress "$suite" --out "$work/t1" --threads 1 > /dev/null || fail "failed at 1 thread"
      cmp "$work/t1/report.md" "$work/t2/report.md" || fail "report.md differs between 1 and 2 threads"
      cmp "$work/t1/junit.xml" "$work/t2/junit.xml" || fail "junit.xml differs between 1 and 2 threads"
    fi
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "ok: $mode"
