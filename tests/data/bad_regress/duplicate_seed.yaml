name: bad
cases:
  - name: wood
    scenario: ../../../scenarios/locales/wood1-8.yaml
    seeds: [108, 109, 108]
    expect:
      - {metric: stops, min: 1}
