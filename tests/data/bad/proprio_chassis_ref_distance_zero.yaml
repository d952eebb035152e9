locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  structure:
    chassis_ref_distance_m: 0
