name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: end_reason, min: 1}
