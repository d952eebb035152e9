locale:
  id: wood1-7
  ground:
    - {class: grass, length_m: 8}
    - {class: bush}
  above_ground: {class: bramble}
