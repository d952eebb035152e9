name: x
locales:
  - {name: a, scenario: ../../../scenarios/locales/veg2-1.yaml}
vision: {min_range_m: 10, max_range_m: 5}
