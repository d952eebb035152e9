name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: [0.4, 5]
seeds: [1, 2]
metrics: [stops]
