locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  chassis_width_m: 0.7
  bumper_z_m: [0.36, 0.10]
