name: bad
scenario: ../../sweep/tiny.yaml
seeds: [1]
metrics: [stops, wheel_slip]
