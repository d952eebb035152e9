name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: stops, min: 1}
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: stops, max: 9}
