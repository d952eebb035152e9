name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: [0.4, 0.6]
  trial.sped_mps: [1]
seeds: [1]
metrics: [stops]
