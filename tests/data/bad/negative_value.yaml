locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  wheel_mass_kg: -3
