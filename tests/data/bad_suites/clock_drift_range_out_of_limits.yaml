# A drift range beyond what the board clock admits.
name: small
clock_drift_range_ppm: [-50, 5000]
boards:
  - {name: labjack, rate_hz: 12500}
types:
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 1, range: 3, unit: g}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack, axis: [0, 0, 1]}
