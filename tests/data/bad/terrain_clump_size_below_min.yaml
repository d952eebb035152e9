locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  terrain:
    clump_size_m: 0.1
