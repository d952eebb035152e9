#!/usr/bin/env bash
# The key table of a reference document is what `lagrsim schema [--experiment]` prints.
# Usage: docs_reference_test.sh LAGRSIM DOC.md [schema options...]
# Each side is written to a file first, so a failing command or a document without the table
# fails the test instead of comparing two empty lists.
set -euo pipefail
bin=$1 doc=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$bin" schema "$@" > "$tmp/schema" || fail "lagrsim schema $* exited with $?"
[ -f "$doc" ] || fail "no $doc"
sed -n '/^| key |/,$p' "$doc" > "$tmp/doc"
[ "$(wc -l < "$tmp/schema")" -gt 10 ] || fail "lagrsim schema $* printed no table"
[ "$(wc -l < "$tmp/doc")" -gt 10 ] || fail "$doc has no key table (a line starting '| key |')"
diff "$tmp/schema" "$tmp/doc" || fail "$doc is out of date: regenerate it (tools/gen_docs.sh)"
echo "$doc up to date"
