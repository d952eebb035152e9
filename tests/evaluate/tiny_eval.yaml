# The reduced suite of the evaluate tests: four cheap locales, a one-sensor selection on one
# window length with a small grid, the proprio experiment with its winner.
name: tiny-eval
seed: 1
locales:
  - {name: train_a, scenario: locales/train_a.yaml, role: train}
  - {name: train_b, scenario: locales/train_b.yaml, role: train}
  - {name: val, scenario: locales/val.yaml, role: validation}
  - {name: test, scenario: locales/test.yaml, role: test}
classifier: {log2_c: [1, 5], log2_gamma: [-3, 0]}
selection: {window_s: [0.2], max_sensors: 2, baseline: imu-xAccel, top: 3}
proprio: {sensors: [], window_s: 0.2, mode_filter: 5}
