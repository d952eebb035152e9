# A sensor names a board the suite does not define.
name: small
boards:
  - {name: labjack, rate_hz: 12500}
  - {name: ni9234, rate_hz: 51200}
types:
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 1, range: 3, unit: g}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: ni9233}
