name: bad
cases:
  - name: thesis
    experiment: ../../../scenarios/experiments/thesis.yaml
    expect:
      - {metric: selection.min_of_min, min: 0.5}
      - {metric: stops, min: 5}
