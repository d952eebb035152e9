# A mount site placed 1 m ahead of the bumper, outside the vehicle.
suite: mount_outside_vehicle.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
vehicle:
  mounts:
    - {name: probe, structure: bumper, pos_m: [1.5, 0.0, 0.3]}
