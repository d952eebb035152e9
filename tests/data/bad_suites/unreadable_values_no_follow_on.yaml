# Values that cannot be read keep their defaults; checks that would use those defaults are skipped
# (no Nyquist error from the default 1000 Hz bandwidth or the default 44100 Hz rate, no unknown
# type for a sensor whose type may be the entry that is not a mapping).
name: follow-on
boards:
  - {name: slow-daq, rate_hz: 800}
  - {name: bad-daq, rate_hz: -1}
types:
  - {name: mems_accel, bandwidth_hz: -500, highpass_hz: 2000}
  - piezo_contact
sensors:
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: slow-daq}
  - {name: contact-axle-up, type: piezo_contact, mount: axle-suite, board: slow-daq}
  - {name: adxl-bumper-up, type: mems_accel, mount: bumper-suite, board: bad-daq, bandwidth_hz: 30000}
