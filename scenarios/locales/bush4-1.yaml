# bush4-1 (thesis Table 3.5): grass ending at a hedge of bushes. Previous locale.
name: bush4-1
seed: 401
locale:
  id: bush4-1
  role: previous
  description: mown grass ending at a row of dense bushes
  path_length_m: 14
  ground:
    - {class: grass}
  above_ground: {class: bush, depth_m: 3, width_m: 14}
  off_path:
    - {class: bush, count: 3, min_offset_m: 2.5, max_offset_m: 9}
  terrain: {roughness_scale: 0.9, moisture: 0.4}
