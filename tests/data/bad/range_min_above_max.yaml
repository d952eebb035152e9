locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  patches:
    - {class: grass-leaves, radius_m: [1.6, 0.6]}
