name: bad
cases:
  - name: thesis
    experiment: ../../../scenarios/experiments/thesis.yaml
    expect:
      - {metric: proprio.recall.cactus, min: 0.5}
