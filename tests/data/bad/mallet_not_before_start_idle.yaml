locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  start_idle_s: 2.0
  mallet_time_s: 2.0
