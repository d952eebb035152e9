locale:
  id: wood1-7
  ground:
    - {class: gras}
  above_ground: {class: bramble}
