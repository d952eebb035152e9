locale:
  id: wood1-7
  path_length_m: sixteen
  ground:
    - {class: grass}
  above_ground: {class: bramble}
