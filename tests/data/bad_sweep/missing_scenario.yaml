name: bad
scenario: no_such_scenario.yaml
seeds: [1]
metrics: [stops]
