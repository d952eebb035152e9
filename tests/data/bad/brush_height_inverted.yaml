locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  brush:
    - {class: vegSoft, within: grass, height_m: [0.5, 0.2]}
