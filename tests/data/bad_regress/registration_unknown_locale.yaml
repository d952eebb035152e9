name: bad
cases:
  - name: thesis
    experiment: ../../../scenarios/experiments/thesis.yaml
    expect:
      - {metric: registration.quality.nowhere1-1, min: 0.9}
