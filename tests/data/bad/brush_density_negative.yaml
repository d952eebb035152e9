locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  brush:
    - {class: vegSoft, within: grass, density_per_m2: -1}
