locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  off_path:
    - {class: bush, min_offset_m: 6, max_offset_m: 4}
