name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: stops, min: 5, max: 2}
