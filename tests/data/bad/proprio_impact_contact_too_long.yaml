locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  structure:
    impact_contact_s: 0.5
