# The seven thesis locales (thesis Table 3.5) as a regression suite (docs/regression.md).
# Bounds come from the procedure (thesis §3.3, SPEC.md §3), not from measured values:
# - stops: one per 2 m waypoint along the path (path_length_m / 2), at most one short where the
#   path meets the above-ground class;
# - duration: every stop 3.5 s plus 2 m at 0.5 m/s (7.5 s per waypoint) at least, and at most
#   12 s per waypoint plus 20 s for the start and the final drive;
# - end: a hard class (bush, treeBig) stops the robot at the bumper within a body length; a soft
#   one (bramble, vegSoft) is pushed into until the robot stalls or has driven the final 4 m;
# - the class ahead is labelled, with at least one ground class before it;
# - signals: the bumper microphone and the axle accelerometer are live (RMS above 1e-4 of full
#   scale, the order of their noise floor) and ranged (below 0.5 RMS, clipping under 1 %);
# - lidar: every stop's window (3 s at 50 scans/s) returns at least 10 000 points; cameras: an
#   image pair at every extero stop;
# - projection: a lidar point the left camera sees clearly (not hidden, on a surface, 3 px from a
#   class boundary) lands on a pixel painted with its own class: both come from the one scene
#   and the calibration in trial.yaml, so only the cloud's range noise (a few cm) may move a
#   point across a boundary; 0.95 (a 1 degree calibration error moves points by ~9 cm at 5 m).
# Runs under ctest label `slow` (tests/regress/CMakeLists.txt).
name: thesis
cases:
  - name: bramble1-1
    scenario: ../locales/bramble1-1.yaml
    seeds: [11]
    expect:
      - {metric: stops, min: 8, max: 9}
      - {metric: end_reason, one_of: [stall, distance]}
      - {metric: final_drive_m, min: 0.5, max: 4.1}
      - {metric: duration_s, min: 67.5, max: 128}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bramble, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 8}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: bush4-1
    scenario: ../locales/bush4-1.yaml
    seeds: [401]
    expect:
      - {metric: stops, min: 6, max: 7}
      - {metric: end_reason, one_of: [bumper]}
      - {metric: final_drive_m, min: 0, max: 1.5}
      - {metric: duration_s, min: 52.5, max: 104}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bush, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 6}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: sea2-11
    scenario: ../locales/sea2-11.yaml
    seeds: [211]
    expect:
      - {metric: stops, min: 7, max: 8}
      - {metric: end_reason, one_of: [stall, distance]}
      - {metric: final_drive_m, min: 0.5, max: 4.1}
      - {metric: duration_s, min: 60, max: 116}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.vegSoft, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 7}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: tree2-1
    scenario: ../locales/tree2-1.yaml
    seeds: [201]
    expect:
      - {metric: stops, min: 7, max: 8}
      - {metric: end_reason, one_of: [bumper]}
      - {metric: final_drive_m, min: 0, max: 1.5}
      - {metric: duration_s, min: 60, max: 116}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.treeBig, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 7}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: veg2-1
    scenario: ../locales/veg2-1.yaml
    seeds: [21]
    expect:
      - {metric: stops, min: 6, max: 7}
      - {metric: end_reason, one_of: [stall, distance]}
      - {metric: final_drive_m, min: 0.5, max: 4.1}
      - {metric: duration_s, min: 52.5, max: 104}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bramble, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 6}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: wood1-7
    scenario: ../locales/wood1-7.yaml
    seeds: [107]
    expect:
      - {metric: stops, min: 6, max: 7}
      - {metric: end_reason, one_of: [stall, distance]}
      - {metric: final_drive_m, min: 0.5, max: 4.1}
      - {metric: duration_s, min: 52.5, max: 104}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bramble, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 6}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
  - name: wood1-8
    scenario: ../locales/wood1-8.yaml
    seeds: [108]
    # The strips carry growth (locale.brush, docs/locales.md): a bramble brush patch on the path
    # may hold the robot on the way to a waypoint, and the trial then ends there by a stall
    # (seed 108: at 8 m, after 4 stops). The first three waypoints lie on open grass.
    expect:
      - {metric: stops, min: 3, max: 6}
      - {metric: end_reason, one_of: [stall, distance]}
      - {metric: final_drive_m, min: 0, max: 4.1}
      - {metric: duration_s, min: 30, max: 92}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bramble, equals: 1}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: extero_stops, min: 3}
      - {metric: lidar.points_per_stop_min, min: 10000}
      - {metric: lidar.points_per_stop_mean, min: 10000}
      - {metric: camera.images_present, equals: 1}
      - {metric: camera.projection_agreement, min: 0.95}
