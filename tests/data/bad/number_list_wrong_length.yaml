locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  mounts:
    - {name: lidar, pos_m: [-0.10, 1.05]}
