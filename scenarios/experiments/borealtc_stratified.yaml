# BorealTC (LaRocque et al., IROS 2024; CC0), imported with
#   lagrsim import borealtc <copy> --out out/borealtc/logs
# (docs/borealtc.md): one TrialLog per run, every run a `train` locale of the pool. Protocol
# stratified-windows. Run with
#   lagrsim experiment proprio scenarios/experiments/borealtc_stratified.yaml --out out/borealtc/stratified
name: borealtc-stratified
seed: 1
locales:
  - {name: asphalt-00, log: ../../out/borealtc/logs/asphalt-00, role: train}
  - {name: asphalt-01, log: ../../out/borealtc/logs/asphalt-01, role: train}
  - {name: asphalt-02, log: ../../out/borealtc/logs/asphalt-02, role: train}
  - {name: asphalt-03, log: ../../out/borealtc/logs/asphalt-03, role: train}
  - {name: asphalt-04, log: ../../out/borealtc/logs/asphalt-04, role: train}
  - {name: asphalt-05, log: ../../out/borealtc/logs/asphalt-05, role: train}
  - {name: asphalt-06, log: ../../out/borealtc/logs/asphalt-06, role: train}
  - {name: flooring-00, log: ../../out/borealtc/logs/flooring-00, role: train}
  - {name: flooring-01, log: ../../out/borealtc/logs/flooring-01, role: train}
  - {name: flooring-02, log: ../../out/borealtc/logs/flooring-02, role: train}
  - {name: flooring-03, log: ../../out/borealtc/logs/flooring-03, role: train}
  - {name: flooring-05, log: ../../out/borealtc/logs/flooring-05, role: train}
  - {name: flooring-07, log: ../../out/borealtc/logs/flooring-07, role: train}
  - {name: flooring-08, log: ../../out/borealtc/logs/flooring-08, role: train}
  - {name: flooring-09, log: ../../out/borealtc/logs/flooring-09, role: train}
  - {name: ice-00, log: ../../out/borealtc/logs/ice-00, role: train}
  - {name: ice-02, log: ../../out/borealtc/logs/ice-02, role: train}
  - {name: ice-03, log: ../../out/borealtc/logs/ice-03, role: train}
  - {name: ice-04, log: ../../out/borealtc/logs/ice-04, role: train}
  - {name: ice-05, log: ../../out/borealtc/logs/ice-05, role: train}
  - {name: ice-06, log: ../../out/borealtc/logs/ice-06, role: train}
  - {name: ice-07, log: ../../out/borealtc/logs/ice-07, role: train}
  - {name: ice-08, log: ../../out/borealtc/logs/ice-08, role: train}
  - {name: ice-09, log: ../../out/borealtc/logs/ice-09, role: train}
  - {name: ice-10, log: ../../out/borealtc/logs/ice-10, role: train}
  - {name: ice-11, log: ../../out/borealtc/logs/ice-11, role: train}
  - {name: ice-12, log: ../../out/borealtc/logs/ice-12, role: train}
  - {name: sandy-loam-00, log: ../../out/borealtc/logs/sandy-loam-00, role: train}
  - {name: sandy-loam-01, log: ../../out/borealtc/logs/sandy-loam-01, role: train}
  - {name: sandy-loam-02, log: ../../out/borealtc/logs/sandy-loam-02, role: train}
  - {name: sandy-loam-03, log: ../../out/borealtc/logs/sandy-loam-03, role: train}
  - {name: sandy-loam-04, log: ../../out/borealtc/logs/sandy-loam-04, role: train}
  - {name: sandy-loam-05, log: ../../out/borealtc/logs/sandy-loam-05, role: train}
  - {name: sandy-loam-06, log: ../../out/borealtc/logs/sandy-loam-06, role: train}
  - {name: sandy-loam-07, log: ../../out/borealtc/logs/sandy-loam-07, role: train}
  - {name: sandy-loam-08, log: ../../out/borealtc/logs/sandy-loam-08, role: train}
  - {name: sandy-loam-09, log: ../../out/borealtc/logs/sandy-loam-09, role: train}
  - {name: sandy-loam-10, log: ../../out/borealtc/logs/sandy-loam-10, role: train}
  - {name: sandy-loam-11, log: ../../out/borealtc/logs/sandy-loam-11, role: train}
  - {name: sandy-loam-12, log: ../../out/borealtc/logs/sandy-loam-12, role: train}
  - {name: sandy-loam-13, log: ../../out/borealtc/logs/sandy-loam-13, role: train}
  - {name: snow-00, log: ../../out/borealtc/logs/snow-00, role: train}
  - {name: snow-01, log: ../../out/borealtc/logs/snow-01, role: train}
  - {name: snow-02, log: ../../out/borealtc/logs/snow-02, role: train}
  - {name: snow-03, log: ../../out/borealtc/logs/snow-03, role: train}
  - {name: snow-04, log: ../../out/borealtc/logs/snow-04, role: train}
  - {name: snow-05, log: ../../out/borealtc/logs/snow-05, role: train}
  - {name: snow-06, log: ../../out/borealtc/logs/snow-06, role: train}
  - {name: snow-07, log: ../../out/borealtc/logs/snow-07, role: train}
  - {name: snow-08, log: ../../out/borealtc/logs/snow-08, role: train}
  - {name: snow-09, log: ../../out/borealtc/logs/snow-09, role: train}
  - {name: snow-10, log: ../../out/borealtc/logs/snow-10, role: train}
  - {name: snow-11, log: ../../out/borealtc/logs/snow-11, role: train}
  - {name: snow-12, log: ../../out/borealtc/logs/snow-12, role: train}
  - {name: snow-13, log: ../../out/borealtc/logs/snow-13, role: train}
  - {name: snow-14, log: ../../out/borealtc/logs/snow-14, role: train}
  - {name: snow-15, log: ../../out/borealtc/logs/snow-15, role: train}
  - {name: snow-16, log: ../../out/borealtc/logs/snow-16, role: train}
  - {name: snow-17, log: ../../out/borealtc/logs/snow-17, role: train}
  - {name: snow-18, log: ../../out/borealtc/logs/snow-18, role: train}
  - {name: snow-19, log: ../../out/borealtc/logs/snow-19, role: train}
  - {name: snow-20, log: ../../out/borealtc/logs/snow-20, role: train}
  - {name: snow-21, log: ../../out/borealtc/logs/snow-21, role: train}
  - {name: snow-22, log: ../../out/borealtc/logs/snow-22, role: train}
  - {name: snow-23, log: ../../out/borealtc/logs/snow-23, role: train}
  - {name: snow-24, log: ../../out/borealtc/logs/snow-24, role: train}
  - {name: snow-25, log: ../../out/borealtc/logs/snow-25, role: train}
  - {name: snow-26, log: ../../out/borealtc/logs/snow-26, role: train}
pipeline: {features: gianna+shape, combination: concatenate, overlap: 0.5}
classifier: {kernel: rbf, folds: 5, holdout_fraction: 0.5}
proprio:
  sensors: [imu-wx, imu-wy, imu-wz, imu-ax, imu-ay, imu-az, cur-left, cur-right, vel-left, vel-right]
  window_s: 2.0
  mode_filter: 1
  protocol: stratified-windows
  folds: 5
