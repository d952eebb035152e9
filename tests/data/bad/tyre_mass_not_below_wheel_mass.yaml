locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  tyre_mass_kg: 3.0
