name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: proprio.min_of_min, min: 0.5}
