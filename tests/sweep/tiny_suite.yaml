# One low-rate signal (the IMU's forward axis at 400 Hz): the cheapest suite, so a sweep point
# of the sweep tests costs the physics of a short trial and little synthesis.
name: tiny
boards:
  - {name: lagr-lowlevel, rate_hz: 400, clock_offset_s: 0, clock_drift_ppm: 0, bits: 16}
types:
  - {name: imu_accel, medium: solid, bandwidth_hz: 100, lowpass_order: 4, noise_density: 2.0e-4,
     range: 5, unit: g, remove_gravity: true}
sensors:
  - {name: imu-xAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [1, 0, 0]}
