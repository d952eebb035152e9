name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trail.speed_mps: [0.4]
seeds: [1]
metrics: [stops]
