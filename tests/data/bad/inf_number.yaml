locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  max_duration_s: .inf
pose_estimate:
  initial_yaw_error_deg: -.inf
