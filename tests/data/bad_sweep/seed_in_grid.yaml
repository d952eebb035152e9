name: bad
scenario: ../../sweep/tiny.yaml
grid:
  seed: [1, 2]
seeds: [1]
metrics: [stops]
