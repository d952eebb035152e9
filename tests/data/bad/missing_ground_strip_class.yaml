locale:
  id: wood1-7
  ground:
    - {length_m: 6}
    - {class: grass}
  above_ground: {class: bramble}
