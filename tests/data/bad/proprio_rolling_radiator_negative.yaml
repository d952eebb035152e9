locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  air:
    rolling_radiator_m: -0.1
