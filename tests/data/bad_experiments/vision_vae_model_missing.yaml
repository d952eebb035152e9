name: x
locales:
  - {name: a, scenario: ../../../scenarios/locales/veg2-1.yaml}
vision: {features: vae, vae_model: no_such.model}
