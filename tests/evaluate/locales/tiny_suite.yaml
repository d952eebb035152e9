# Two low-rate IMU signals: the cheapest sensor suite for the evaluate tests.
name: tiny-eval
boards:
  - {name: lagr-lowlevel, rate_hz: 400, clock_offset_s: 0, clock_drift_ppm: 0, bits: 16}
types:
  - {name: imu_accel, medium: solid, bandwidth_hz: 100, lowpass_order: 4, noise_density: 2.0e-4,
     range: 5, unit: g, remove_gravity: true}
sensors:
  - {name: imu-xAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [1, 0, 0]}
  - {name: imu-zAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [0, 0, 1]}
