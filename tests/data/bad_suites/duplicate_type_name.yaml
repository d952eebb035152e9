# Two sensor types with the same name.
name: small
boards:
  - {name: labjack, rate_hz: 12500, bits: 16}
types:
  - {name: mems_accel, bandwidth_hz: 500}
  - {name: mems_accel, bandwidth_hz: 1600}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack, axis: [0, 0, 1]}
