locale:
  id: wood1-7
  path_length_m: 2
  ground:
    - {class: grass}
  above_ground: {class: bramble}
