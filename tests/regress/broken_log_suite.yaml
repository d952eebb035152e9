# A deliberately broken expectation on the hand-made TrialLog of tests/data (2 stops): the
# command must fail, mark the row and write a JUnit <failure> (regress_cli.sh broken).
name: broken
cases:
  - name: handmade
    log: ../data/triallog_min
    expect:
      - {metric: stops, equals: 2}
      - {metric: stops, min: 5}
      - {metric: end_reason, equals: stall}
