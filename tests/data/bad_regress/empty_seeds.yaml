name: bad
cases:
  - name: wood
    scenario: ../../../scenarios/locales/wood1-8.yaml
    seeds: []
    expect:
      - {metric: stops, min: 1}
