#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and simulates every thesis locale of
# scenarios/locales/ into out/default/<locale>/ (TrialLogs with the 19 proprioceptive signals,
# and a lidar cloud, an image pair and painted masks at every stop), printing a summary table
# that is also written to out/default/summary.md; draws per-class spectrograms, signal tables
# and lidar-on-image figures into out/default/figures/; then runs the thesis's proprioceptive
# experiments on those logs: the 380-run sensor selection (out/default/selection/) and the proprio
# experiment with its winner (out/default/proprio/); the VAE (out/default/vae/), the vision floor,
# ceiling and self-supervision and Tables 7.14-7.16 on its features (out/default/experiments/)
# and on mean RGB (out/default/experiments_rgb/); the registration quality of
# every locale (out/default/registration_quality.md) and the self-supervised terrain map's
# accuracy (out/default/terrain_map_quality.md).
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
for l in bramble1-1 tree2-1 bush4-1 wood1-7; do
  $bin project "out/default/$l" --stop 3 --color class --out "out/default/figures/lidar_class_$l.png" > /dev/null
  $bin project "out/default/$l" --stop 3 --color range --out "out/default/figures/lidar_range_$l.png" > /dev/null
done
echo "figures and tables in out/default/figures/"
# The thesis suite over the logs just written (roles of scenarios/experiments/thesis.yaml).
sed -e 's#scenario: \.\./locales/\([a-z0-9-]*\)\.yaml#log: \1#' scenarios/experiments/thesis.yaml > out/default/thesis_suite.yaml
$bin select-sensors out/default/thesis_suite.yaml --out out/default/selection --force
$bin experiment proprio out/default/thesis_suite.yaml --out out/default/proprio --selection out/default/selection --force
# The vision floor, ceiling and self-supervision with the proprio winner, and thesis Tables
# 7.14-7.16 (reduced defaults: docs/registration.md), then the registration quality of every
# locale against truth/ (evaluation of the simulated logs).
# The thesis's patch features: the VAE (§6.1) trained on left-camera patches of the suite's
# non-test locales (reduced default, docs/vae.md), then the experiments on its latent means, and
# the same experiments on mean RGB, the colour baseline.
$bin train-vae out/default/thesis_suite.yaml --out out/default/vae --force
{ cat out/default/thesis_suite.yaml; echo "vision: {features: vae, vae_model: vae/vae.model}"; } > out/default/thesis_vae_suite.yaml
$bin experiment all out/default/thesis_vae_suite.yaml --out out/default/experiments --selection out/default/selection --force
$bin experiment all out/default/thesis_suite.yaml --out out/default/experiments_rgb --selection out/default/selection --force
$bin registration-quality $logs --suite out/default/thesis_suite.yaml > out/default/.registration_quality.md.tmp
mv out/default/.registration_quality.md.tmp out/default/registration_quality.md
$bin terrain-map-quality out/default/experiments/terrain_map/selfsup.yaml out/default/bramble1-1 --suite out/default/thesis_vae_suite.yaml > out/default/.terrain_map_quality.md.tmp
mv out/default/.terrain_map_quality.md.tmp out/default/terrain_map_quality.md
# One self-contained page of everything above: every table and figure, the runs' scenario and seed.
$bin report out/default
