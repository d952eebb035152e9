# veg2-1 (thesis Table 3.5): grass into bramble. Validation locale for sensor selection.
name: veg2-1
seed: 21
locale:
  id: veg2-1
  role: validation
  description: overgrown field margin, grass leading into bramble
  path_length_m: 14
  ground:
    - {class: grass}
  above_ground: {class: bramble, depth_m: 6, width_m: 14}
  off_path:
    - {class: bramble, count: 2, min_offset_m: 2.5, max_offset_m: 9}
  terrain: {roughness_scale: 1.15, stem_density_scale: 0.9, moisture: 0.55}
