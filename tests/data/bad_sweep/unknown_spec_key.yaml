name: bad
scenario: ../../sweep/tiny.yaml
sedes: [1]
seeds: [1]
metrics: [stops]
