#!/usr/bin/env bash
# perception_sync_locale: simulates a thesis locale with lagrsim, then runs ClockSyncLocale.* of
# perception_test on its TrialLog. Fails if the simulation fails, the test fails, or the filter
# ran no test (the test is registered only when LAGR_SYNC_LOG is set).
set -euo pipefail
lagrsim=$1 locale=$2 perception_test=$3
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$lagrsim" simulate "$locale" --out "$d/log" >/dev/null
LAGR_SYNC_LOG="$d/log" "$perception_test" --gtest_filter='ClockSyncLocale.*' | tee "$d/out"
grep -q '^\[       OK \] ClockSyncLocale.MeasuredAccuracy' "$d/out" || {
  echo "FAIL: ClockSyncLocale.MeasuredAccuracy did not run and pass"
  exit 1
}
