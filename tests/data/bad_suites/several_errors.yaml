# Several problems in one suite: every one is reported, in file order, without follow-on errors.
name: several
boards:
  - {name: labjack, rate_hz: 0, bits: 16}
  - {name: ni9234, rate_hz: 51200, clock_drift_ppm: 5000}
types:
  - {name: mems_accel, bandwidth_hz: 500, lowpass_order: 1.5}
  - {name: iepe, medium: solid, bandwidth_hz: 10000, highpass_hz: 0.5}
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack}
  - {name: iepe-axle-up, type: iepe_10g, mount: axle-suite, board: ni9234}
  - {name: iepe-axle-up, type: iepe, mount: axle-suite, board: ni9234, rang: 10}
  - {name: iepe-roof, type: iepe, mount: roof, board: ni9234, axis: [0, 0, 0]}
