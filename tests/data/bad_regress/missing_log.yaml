name: bad
cases:
  - name: handmade
    log: ../no_such_log
    expect:
      - {metric: stops, min: 1}
