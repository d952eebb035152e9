name: bad
scenario: ../../sweep/tiny.yaml
seeds: [1]
metrics: [stops, selection.min_of_min]
