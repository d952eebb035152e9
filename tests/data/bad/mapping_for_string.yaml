locale:
  id:
    name: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
