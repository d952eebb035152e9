# wood1-8 (thesis Table 3.5): a second bramble/grass trial in the same wood; VAE training data only.
name: wood1-8
seed: 108
locale:
  id: wood1-8
  role: vae
  description: grass and bramble further along the same wood
  path_length_m: 12
  ground:
    - {class: grass}
  above_ground: {class: bramble, depth_m: 6, width_m: 14}
  off_path:
    - {class: bramble, count: 3, min_offset_m: 2.5, max_offset_m: 9}
  terrain: {roughness_scale: 1.2, stem_density_scale: 1.15, moisture: 0.45}
