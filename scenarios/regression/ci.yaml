# The reduced regression suite of CI (ctest -L scenario; docs/regression.md): the two shortest
# thesis locales, one ending soft (bramble: stall or the final 4 m) and one hard (a hedge of bush:
# the bumper), simulated without lidar and cameras, so only trial and signal facts are bounded.
# Bounds follow the procedure as in thesis.yaml (not measured values). The up accelerometer
# carries 1 g of gravity on its 3 g range: RMS about 0.33 of full scale. Below 1 Hz it is that
# gravity alone, cos(tilt) g: 1/3 of full scale on level ground, 0.322 at the 15 degrees of
# tilt no thesis site exceeds, so [0.31, 0.34]; the rolling vibration (20-400 Hz) is live and
# below that 1 g.
name: ci
cases:
  - name: wood1-8
    scenario: ../locales/wood1-8.yaml
    no_extero: true
    seeds: [108, 109]
    # The strips carry growth (locale.brush, docs/locales.md): a bramble brush patch on the path
    # may hold the robot on the way to a waypoint, and the trial then ends there by a stall
    # (seed 108: at 8 m, after 4 stops). The first three waypoints lie on open grass. Since the
    # tyre's compliance became a joint (sim/lagr_model.cc), seed 109's final drive into the
    # bramble rocks (forward speed 0-0.5 m/s, yaw rate up to 1 rad/s) without ever falling below
    # the stall speed for stall_time_s, and ends by the final drive's timeout at 1.1 m: allowed
    # here, doubtful physics to look at (the thicket's hook and push-back on a compliant tyre).
    expect:
      - {metric: stops, min: 3, max: 6}
      - {metric: end_reason, one_of: [stall, distance, timeout]}
      - {metric: final_drive_m, min: 0, max: 4.1}
      - {metric: duration_s, min: 30, max: 92}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bramble, equals: 1}
      - {metric: extero_stops, equals: 0}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 0.2, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.band_0_1_hz, min: 0.31, max: 0.34}
      - {metric: signal.adxl-axle-up.band_20_400_hz, min: 1.0e-4, max: 0.33}
  - name: bush4-1
    scenario: ../locales/bush4-1.yaml
    no_extero: true
    seeds: [401]
    expect:
      - {metric: stops, min: 6, max: 7}
      - {metric: end_reason, equals: bumper}
      - {metric: final_drive_m, min: 0, max: 1.5}
      - {metric: duration_s, min: 52.5, max: 104}
      - {metric: classes_labelled, min: 2}
      - {metric: labelled.bush, equals: 1}
      - {metric: stall, equals: 0}
      - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
      - {metric: signal.vt500-bumper.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.rms, min: 0.2, max: 0.5}
      - {metric: signal.adxl-axle-up.clip_fraction, max: 0.01}
      - {metric: signal.adxl-axle-up.band_0_1_hz, min: 0.31, max: 0.34}
      - {metric: signal.adxl-axle-up.band_20_400_hz, min: 1.0e-4, max: 0.33}
