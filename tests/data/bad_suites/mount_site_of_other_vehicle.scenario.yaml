# The vehicle renames its mount sites; the suite still uses the old names.
suite: mount_site_of_other_vehicle.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
vehicle:
  mounts:
    - {name: axle-left, body: axle_left, structure: axle, pos_m: [0.0, 0.24, 0.195]}
    - {name: bumper-centre, structure: bumper, pos_m: [0.36, 0.0, 0.26]}
    - {name: axle-suite, remove: true}
    - {name: bumper-suite, remove: true}
trial:
  mallets: [{site: bumper-centre, time_s: 1.0}, {site: axle-left, time_s: 1.5}]
