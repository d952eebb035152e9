locale:
  role: current
  ground:
    - {class: grass}
  above_ground: {class: bramble}
