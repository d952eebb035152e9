locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  inclusions:
    - {class: bramble, within: grass}
