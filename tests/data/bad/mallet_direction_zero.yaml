locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  mallets:
    - {site: axle-suite, direction: [0, 0, 0]}
