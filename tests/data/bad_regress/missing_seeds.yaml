name: bad
cases:
  - name: wood
    scenario: ../../../scenarios/locales/wood1-8.yaml
    expect:
      - {metric: stops, min: 1}
