# A bad value of the suite's vae: counts, reported at its line and column.
name: bad-vae
locales:
  - {name: a, scenario: ../../evaluate/locales/train_a.yaml, role: train}
vae:
  epochs: 0
