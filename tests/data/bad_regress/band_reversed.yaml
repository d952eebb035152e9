name: bad
cases:
  - name: handmade
    log: ../triallog_min
    expect:
      - {metric: signal.vt500-bumper.band_1000_100_hz, max: 0.1}
