# An ADXL (500 Hz bandwidth) on an 800 Hz board: Nyquist is 400 Hz.
name: small
boards:
  - {name: slow-daq, rate_hz: 800}
types:
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 1, range: 3, unit: g}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: slow-daq}
