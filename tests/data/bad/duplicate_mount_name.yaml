locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  mounts:
    - {name: lidar, pos_m: [-0.10, 0.0, 1.05]}
    - {name: imu, pos_m: [-0.30, 0.0, 0.85]}
    - {name: lidar, pos_m: [0.10, 0.0, 1.05]}
