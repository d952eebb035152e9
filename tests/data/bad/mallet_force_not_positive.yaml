locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  mallets:
    - {site: bumper-suite, time_s: 1.0, force_n: 0}
