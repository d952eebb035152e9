locale:
  id: wood1-7
  ground:
    - grass
  above_ground: {class: bramble}
