# wood1-7 (thesis Table 3.5): grass at a wood's edge leading into bramble. Previous locale.
name: wood1-7
seed: 107
locale:
  id: wood1-7
  role: previous
  description: rough grass at the edge of a wood, bramble thicket at the end of the path
  path_length_m: 14
  ground:
    - {class: grass}
  above_ground: {class: bramble, depth_m: 6, width_m: 14}
  off_path:
    - {class: bramble, count: 2, min_offset_m: 2.5, max_offset_m: 9}
  terrain: {roughness_scale: 1.25, stem_density_scale: 1.1, moisture: 0.5}
