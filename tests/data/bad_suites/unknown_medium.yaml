# A type with a medium other than air or solid.
name: small
boards:
  - {name: labjack, rate_hz: 12500, bits: 16}
types:
  - name: hydrophone
    medium: water
    bandwidth_hz: 2000
sensors:
  - {name: puddle, type: hydrophone, mount: axle-suite, board: labjack}
