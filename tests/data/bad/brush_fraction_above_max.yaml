locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  brush:
    - {class: bramble, within: grass, fraction: 0.7}
