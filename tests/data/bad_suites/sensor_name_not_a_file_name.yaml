# A sensor name with a slash (it names the sensor's WAV file).
name: small
boards:
  - {name: labjack, rate_hz: 12500, bits: 16}
types:
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 1, range: 3, unit: g}
sensors:
  - {name: adxl/axle-up, type: mems_accel, mount: axle-suite, board: labjack}
