name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: [0.4]
points:
  - {trial.speed_mps: 0.6}
seeds: [1]
metrics: [stops]
