locale:
  id: wood1-7
  ground: []
  above_ground: {class: bramble}
