locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  mounts:
    - {name: lidar, body: mast, pos_m: [-0.10, 0.0, 1.05]}
