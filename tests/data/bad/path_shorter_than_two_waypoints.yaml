locale:
  id: wood1-7
  path_length_m: 6
  ground:
    - {class: grass}
  above_ground: {class: bramble}
trial:
  waypoint_spacing_m: 4
