locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  off_path:
    - {class: grass-leaves, count: 2}
