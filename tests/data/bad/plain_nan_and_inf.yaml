locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
pose_estimate:
  gyro_bias_dps: nan
  gyro_noise_dps: inf
