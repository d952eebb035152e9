name: bad
cases:
  - name: thesis
    experiment: ../../../scenarios/experiments/thesis.yaml
    seeds: [1]
    expect:
      - {metric: selection.min_of_min, min: 0.5}
