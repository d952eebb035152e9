locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
classes:
  bush:
    radius_m: 0.7
