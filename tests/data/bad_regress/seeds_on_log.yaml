name: bad
cases:
  - name: handmade
    log: ../triallog_min
    seeds: [1]
    expect:
      - {metric: stops, min: 1}
