locale:
  id: sea2-11
  path_length_m: 12
  ground:
    - {class: pavement, length_m: 7}
    - {class: grass, length_m: 6}
  above_ground: {class: vegSoft}
