# A vehicle with no mount sites (every default removed) cannot carry the suite's sensors.
suite: vehicle_without_mounts.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
vehicle:
  mounts:
    - {name: snowball, remove: true}
    - {name: vt500-axle, remove: true}
    - {name: vt500-bumper, remove: true}
    - {name: imu, remove: true}
    - {name: axle-suite, remove: true}
    - {name: bumper-suite, remove: true}
    - {name: lidar, remove: true}
    - {name: camera-left, remove: true}
    - {name: camera-right, remove: true}
trial: {mallets: []}
