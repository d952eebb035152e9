locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  mallets:
    - {site: bumper-suite, time_s: 1.0}
    - {site: tailgate, time_s: 1.5}
