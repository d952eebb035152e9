locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  brush:
    - {class: bush, within: grass}
