name: bad
scenario: ../../sweep/tiny.yaml
grid:
  vehicle.mounts[20].pos_m: [[0, 0, 1]]
seeds: [1]
metrics: [stops]
