# A mount site with an unknown vibration structure.
suite: mount_structure_unknown.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
vehicle:
  mounts:
    - name: roof
      structure: roof
      pos_m: [-0.3, 0.0, 0.7]
