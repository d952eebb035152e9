locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  structure:
    impact_mass_kg: 0
