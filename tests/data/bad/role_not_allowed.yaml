locale:
  id: wood1-7
  role: test
  ground:
    - {class: grass}
  above_ground: {class: bramble}
