#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and simulates every thesis locale of
# scenarios/locales/ into out/default/<locale>/ (TrialLogs with the 19 proprioceptive signals),
# printing a summary table that is also written to out/default/summary.md, then draws per-class
# spectrograms and writes per-class signal tables into out/default/figures/.
# Extra arguments go to `lagrsim batch`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bin=./build/release/tools/lagrsim
$bin batch scenarios/locales/*.yaml --out out/default --force "$@"
mkdir -p out/default/figures
logs=$(for f in scenarios/locales/*.yaml; do echo "out/default/$(basename "$f" .yaml)"; done)
for s in snowball vt500-bumper adxl-axle-up iepe10g-axle-up iepe10g-bumper-forward imu-zAccel; do
  $bin spectrogram $logs --signal "$s" --out "out/default/figures/spectrogram_$s.png"
  $bin signal-table $logs --signal "$s" > "out/default/figures/table_$s.md"
done
echo "figures and tables in out/default/figures/"
