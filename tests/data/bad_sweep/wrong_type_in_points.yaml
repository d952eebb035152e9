name: bad
scenario: ../../sweep/tiny.yaml
points:
  - {trial.speed_mps: 0.4}
  - {trial.speed_mps: fast}
seeds: [1]
metrics: [stops]
