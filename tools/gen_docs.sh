#!/usr/bin/env bash
# Regenerates docs/scenario_reference.md from the scenario structs (`lagrsim schema`).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/tools/lagrsim}
{
  sed -n '1,/^| key |/p' docs/scenario_reference.md | sed '$d'
  "$bin" schema
} > docs/.scenario_reference.md.tmp
mv docs/.scenario_reference.md.tmp docs/scenario_reference.md
