#!/usr/bin/env bash
# size_check.sh must fail on a file over the line limit and on a long function, and pass on a
# tree within both (a tree outside git, so the find branch runs).
set -euo pipefail
check="$(dirname "$0")/size_check.sh"
d="$(mktemp -d /tmp/lagr_size_check.XXXXXX)"
trap 'rm -rf "$d"' EXIT
mkdir -p "$d/core" "$d/tests"
{ echo "int Short() {"; echo "  return 1;"; echo "}"; } >"$d/core/ok.cc"
{ echo "int Long(int a) {"; for i in $(seq 1 160); do echo "  a += $i;"; done; echo "  return a;"; echo "}"; } >"$d/tests/long_test.cc"
bash "$check" "$d" >/dev/null || { echo "FAIL: a clean tree was refused"; exit 1; }
cp "$d/tests/long_test.cc" "$d/core/long.cc"
out=$(bash "$check" "$d" 2>&1) && { echo "FAIL: a 163-line function passed"; exit 1; }
grep -q "core/long.cc:1: a function of 163 lines" <<<"$out" || { echo "FAIL: wrong message: $out"; exit 1; }
rm "$d/core/long.cc"
for i in $(seq 1 701); do echo "// $i"; done >"$d/core/big.h"
out=$(bash "$check" "$d" 2>&1) && { echo "FAIL: a 701-line file passed"; exit 1; }
grep -q "core/big.h has 701 lines" <<<"$out" || { echo "FAIL: wrong message: $out"; exit 1; }
echo "size_check selftest: ok"
