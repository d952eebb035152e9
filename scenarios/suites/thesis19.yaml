# The thesis's 19 proprioceptive signals (thesis Tables 3.4 and 5.4, SPEC.md §4).
# Transducer numbers from the data sheets summarised in shared/SIGNALS.md §5. Board clocks: the
# LAGR's low-level board is the robot's own clock (offset and drift 0); every other board runs
# free and is synchronised afterwards from the mallet bangs. Their offsets and drifts are drawn per
# trial seed from the ranges below (docs/sensor_suites.md): every board was started by hand
# before the trial (positive offsets, so each recording covers it), each on its own quartz crystal.
name: thesis19
clock_offset_range_s: [0.1, 1.5]
clock_drift_range_ppm: [-50, 50]
boards:
  - {name: snowball-usb, rate_hz: 44100, bits: 16}
  - {name: audio-interface, rate_hz: 44100, bits: 24}
  - {name: lagr-lowlevel, rate_hz: 400, clock_offset_s: 0, clock_drift_ppm: 0, bits: 16}
  - {name: labjack, rate_hz: 12500, bits: 16}
  - {name: ni9234, rate_hz: 51200, bits: 24}
types:
  # Blue Snowball: studio condenser, ~20 dB SPL self-noise, 10 kHz bandwidth (thesis Table 3.4).
  - {name: condenser_mic, medium: air, bandwidth_hz: 10000, lowpass_order: 6, highpass_hz: 40,
     noise_density: 2.0e-6, range: 20, unit: Pa}
  # VT500Water electret lavalier: ~34 dB SPL self-noise over 20 kHz.
  - {name: electret_mic, medium: air, bandwidth_hz: 20000, lowpass_order: 6, highpass_hz: 50,
     noise_density: 7.0e-6, range: 20, unit: Pa}
  # Xsens MTi accelerometer: 100 Hz bandwidth after its internal low-pass, gravity removed.
  - {name: imu_accel, medium: solid, bandwidth_hz: 100, lowpass_order: 4, noise_density: 2.0e-4,
     range: 5, unit: g, remove_gravity: true}
  # ADXL335 on an Adafruit breakout: 500 Hz, +-3 g, 150-300 ug/sqrt(Hz); the RC pole plus the
  # anti-alias filter in front of the LabJack give a 6th-order roll-off.
  - {name: mems_accel, medium: solid, bandwidth_hz: 500, lowpass_order: 6, noise_density: 2.0e-4,
     range: 3, unit: g}
  # SF-20 piezo contact microphone: disc resonance ~3 kHz, 200 Hz high-pass from its load,
  # uncalibrated gain (V per g).
  - {name: piezo_contact, medium: solid, bandwidth_hz: 10000, lowpass_order: 6, highpass_hz: 200,
     resonance_hz: 3000, resonance_q: 4, noise_density: 3.0e-5, range: 1.0, gain: 0.25, unit: V}
  # Measurement Specialties 7100A IEPE, 10 g and 50 g, conditioned to 10 kHz (6th-order
  # conditioning filter ahead of the NI 9234).
  - {name: iepe_accel_10g, medium: solid, bandwidth_hz: 10000, lowpass_order: 6, highpass_hz: 0.5,
     noise_density: 8.0e-6, range: 10, unit: g}
  - {name: iepe_accel_50g, medium: solid, bandwidth_hz: 10000, lowpass_order: 6, highpass_hz: 0.5,
     noise_density: 3.0e-5, range: 50, unit: g}
sensors:
  - {name: snowball, type: condenser_mic, mount: snowball, board: snowball-usb}
  - {name: imu-xAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [1, 0, 0]}
  - {name: imu-yAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [0, 1, 0]}
  - {name: imu-zAccel, type: imu_accel, mount: imu, board: lagr-lowlevel, axis: [0, 0, 1]}
  - {name: vt500-axle, type: electret_mic, mount: vt500-axle, board: audio-interface}
  - {name: adxl-axle-forward, type: mems_accel, mount: axle-suite, board: labjack, axis: [1, 0, 0]}
  - {name: adxl-axle-up, type: mems_accel, mount: axle-suite, board: labjack, axis: [0, 0, 1]}
  - {name: contact-axle-up, type: piezo_contact, mount: axle-suite, board: ni9234, axis: [0, 0, 1]}
  - {name: iepe10g-axle-up, type: iepe_accel_10g, mount: axle-suite, board: ni9234, axis: [0, 0, 1]}
  - {name: iepe50g-axle-up, type: iepe_accel_50g, mount: axle-suite, board: ni9234, axis: [0, 0, 1]}
  - {name: vt500-bumper, type: electret_mic, mount: vt500-bumper, board: audio-interface}
  - {name: adxl-bumper-forward, type: mems_accel, mount: bumper-suite, board: labjack, axis: [1, 0, 0]}
  - {name: adxl-bumper-up, type: mems_accel, mount: bumper-suite, board: labjack, axis: [0, 0, 1]}
  - {name: contact-bumper-forward, type: piezo_contact, mount: bumper-suite, board: ni9234, axis: [1, 0, 0]}
  - {name: contact-bumper-up, type: piezo_contact, mount: bumper-suite, board: ni9234, axis: [0, 0, 1]}
  - {name: iepe10g-bumper-forward, type: iepe_accel_10g, mount: bumper-suite, board: ni9234, axis: [1, 0, 0]}
  - {name: iepe10g-bumper-up, type: iepe_accel_10g, mount: bumper-suite, board: ni9234, axis: [0, 0, 1]}
  - {name: iepe50g-bumper-forward, type: iepe_accel_50g, mount: bumper-suite, board: ni9234, axis: [1, 0, 0]}
  - {name: iepe50g-bumper-up, type: iepe_accel_50g, mount: bumper-suite, board: ni9234, axis: [0, 0, 1]}
