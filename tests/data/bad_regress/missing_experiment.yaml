name: bad
cases:
  - name: thesis
    experiment: ../nope/suite.yaml
    expect:
      - {metric: proprio.min_of_min, min: 0.5}
