#!/usr/bin/env bash
# `lagrsim report` end to end, in a real browser. Usage: report_cli.sh LAGRSIM SOURCE_DIR WORK_DIR
# A folder like a run's output (Markdown tables, figures, a TrialLog, a regression suite's
# report with a failed expectation and its junit.xml) becomes one page; headless Chromium
# (Debian's `chromium`, installed by tools/setup.sh) loads it from a file URL with no other
# files around, and the page must show every figure (decoded) and every table; a screenshot is
# taken. Bad input: a non-zero exit, the file named, no page written.
# Exit 77 (ctest: skipped) only when chromium is not installed.
set -uo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "SKIP: chromium is not installed (tools/setup.sh installs it)"; exit 77; }

d=$work/run
mkdir -p "$d/figures" "$d/experiments/floor" "$d/logs"
cp "$src/docs/figures/spectrogram_iepe10g-axle-up.png" "$d/figures/"
cp "$src/docs/registration_tree2-1.png" "$src/docs/registration_bush4-1.png" "$d/experiments/floor/"
cp -r "$src/tests/data/triallog_min" "$d/logs/handmade"
printf '# Summary\n\n| a | b |\n|---|---:|\n| 1 | 2 |\n\n- item\n  - nested\n' > "$d/summary.md"
printf '# Floor\n\n![registration](registration_tree2-1.png)\n\n| class | recall |\n|---|---|\n| grass | 0.5 |\n' \
  > "$d/experiments/floor/floor.md"
# A regression suite with a failing expectation: its report and junit.xml go into the page.
"$bin" regress "$src/tests/regress/broken_log_suite.yaml" --out "$d/regress" > /dev/null 2>&1
[ -s "$d/regress/junit.xml" ] || fail "the regression suite wrote no junit.xml"

"$bin" report "$d" --out "$work/page.html" > "$work/stdout" 2> "$work/stderr" || fail "report: $(cat "$work/stderr")"
grep -q "wrote $work/page.html" "$work/stdout" || fail "no 'wrote' line"
# The page stands alone: move it away from the folder it describes.
mkdir -p "$work/alone" && mv "$work/page.html" "$work/alone/page.html"
rm -rf "$d.moved" && mv "$d" "$d.moved"

figures=$(find "$d.moved" -name '*.png' -not -path '*/logs/*' | wc -l)
tables=$(( $(cat "$d.moved"/summary.md "$d.moved"/experiments/floor/floor.md "$d.moved"/regress/*.md | grep -c '^|[-:| ]*---') + 1 ))
dom=$work/dom.html
"$browser" --headless --no-sandbox --disable-gpu --virtual-time-budget=10000 \
  --dump-dom "file://$work/alone/page.html" > "$dom" 2> "$work/browser.log" || fail "chromium failed: $(tail -3 "$work/browser.log")"
grep -q "data-images=\"$figures/$figures\"" "$dom" \
  || fail "expected $figures of $figures figures decoded, page says $(grep -o 'data-images="[^"]*"' "$dom")"
grep -q "data-tables=\"$tables\"" "$dom" \
  || fail "expected $tables tables, page says $(grep -o 'data-tables="[^"]*"' "$dom")"
grep -q "<td>logs/handmade</td>" "$dom" || fail "the TrialLog is not in the Runs table"
grep -q "<strong>FAIL</strong>" "$dom" || fail "the failed expectation is not marked"
grep -q "junit.xml: 3 test cases, 1 failures" "$dom" || fail "no JUnit summary"
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1280,1600 \
  --screenshot="$work/screenshot.png" "file://$work/alone/page.html" >> "$work/browser.log" 2>&1
[ "$(head -c 8 "$work/screenshot.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] \
  || fail "no screenshot"
[ "$(stat -c %s "$work/screenshot.png")" -gt 20000 ] || fail "the screenshot is (nearly) empty"

# Same folder, same bytes.
"$bin" report "$d.moved" --out "$work/again.html" > /dev/null 2>&1 || fail "second report"
"$bin" report "$d.moved" --out "$work/again2.html" > /dev/null 2>&1 || fail "third report"
cmp -s "$work/again.html" "$work/again2.html" || fail "the page differs between two runs"

# Bad input: a figure that is no image, a folder that does not exist; nothing written.
printf 'junk' > "$d.moved/figures/broken.png"
if "$bin" report "$d.moved" --out "$work/bad.html" > /dev/null 2> "$work/err"; then fail "accepted a broken figure"; fi
grep -q "figures/broken.png: not an image OpenCV can decode" "$work/err" || fail "unclear message: $(cat "$work/err")"
[ ! -e "$work/bad.html" ] || fail "a failed report left a page"
if "$bin" report "$work/nope" > /dev/null 2> "$work/err"; then fail "accepted a missing folder"; fi
grep -q "nope: no such folder" "$work/err" || fail "unclear message: $(cat "$work/err")"
ls "$work" | grep -q '\.tmp' && fail "a temporary file was left behind"
echo "PASS: $figures figures and $tables tables in Chromium; screenshot $work/screenshot.png"
