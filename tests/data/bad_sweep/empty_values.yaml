name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: []
seeds: [1]
metrics: [stops]
