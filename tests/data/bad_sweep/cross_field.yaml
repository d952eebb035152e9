name: bad
scenario: ../../sweep/tiny.yaml
grid:
  trial.speed_mps: [0.4, 0.6]
  trial.waypoint_spacing_m: [2, 3]
seeds: [1]
metrics: [stops]
