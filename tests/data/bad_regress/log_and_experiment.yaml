name: bad
cases:
  - name: thesis
    log: ../triallog_min
    experiment: ../../../scenarios/experiments/thesis.yaml
    expect:
      - {metric: proprio.min_of_min, min: 0.5}
