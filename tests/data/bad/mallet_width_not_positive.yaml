locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  mallets:
    - {site: axle-suite, time_s: 1.0, width_s: -0.001}
