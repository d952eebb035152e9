locale:
  id: ""
  ground:
    - {class: grass}
  above_ground: {class: bramble}
