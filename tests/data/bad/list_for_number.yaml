locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble, depth_m: [4, 6]}
