locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  start_idle_s: 2.0
  mallets:
    - {site: bumper-suite, time_s: 1.0}
    - {site: axle-suite, time_s: 2.0}
