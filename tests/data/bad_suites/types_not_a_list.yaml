# A suite whose types are a mapping instead of a list.
name: small
boards:
  - {name: labjack, rate_hz: 12500, bits: 16}
types:
  mems_accel: {bandwidth_hz: 500}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack, axis: [0, 0, 1]}
