# A sensor narrows a 200 Hz high-passed piezo to 100 Hz: nothing would pass.
name: small
boards:
  - {name: ni9234, rate_hz: 51200}
types:
  - {name: piezo_contact, bandwidth_hz: 10000, highpass_hz: 200, unit: V}
sensors:
  - {name: contact-axle-up, type: piezo_contact, mount: axle-suite, board: ni9234,
     bandwidth_hz: 100}
