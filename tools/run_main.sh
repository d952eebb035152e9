#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and simulates every thesis locale of
# scenarios/locales/ into out/default/<locale>/ (TrialLogs), printing a summary table that is
# also written to out/default/summary.md. Extra arguments go to `lagrsim batch`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/release/tools/lagrsim batch scenarios/locales/*.yaml --out out/default --force "$@"
