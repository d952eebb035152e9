name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: stops, equals: many}
