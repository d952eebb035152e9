locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
pose_estimate:
  encoder_ticks_per_rev: 99999999999
