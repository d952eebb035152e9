# The range clock offsets are drawn from has its bounds swapped.
name: small
clock_offset_range_s: [1.5, 0.1]
boards:
  - {name: labjack, rate_hz: 12500}
types:
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 1, range: 3, unit: g}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack, axis: [0, 0, 1]}
