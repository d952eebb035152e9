name: bad
cases:
  - name: thesis
    experiment: ../../../scenarios/experiments/thesis.yaml
    expect:
      - {metric: selection.winner, min: 0.5}
