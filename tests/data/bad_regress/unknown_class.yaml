name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: labelled.cactus, equals: 1}
