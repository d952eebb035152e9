name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: [0.4]
seeds: []
metrics: [stops]
