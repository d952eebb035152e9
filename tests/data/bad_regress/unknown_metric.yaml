name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: stops, min: 1}
      - {metric: wheel_slip, max: 0.1}
