# sea2-11 (thesis Table 3.5): grass leading into soft vegetation. Previous (training) locale.
name: sea2-11
seed: 211
locale:
  id: sea2-11
  role: previous
  description: open lawn ending in tall soft vegetation the robot drives through
  path_length_m: 16
  ground:
    - {class: grass}
  above_ground: {class: vegSoft, depth_m: 7, width_m: 16}
  off_path:
    - {class: vegSoft, count: 2, min_offset_m: 2.5, max_offset_m: 9}
  terrain: {roughness_scale: 1.1, stem_density_scale: 1.0, moisture: 0.6}
