# bramble1-1 (thesis Table 3.5): the current (test) locale. Pavement, then dead leaves on grass,
# ending in bramble; big trees stand off the path only (the thesis's off-path treeBig case).
name: bramble1-1
seed: 11
locale:
  id: bramble1-1
  role: current
  description: parking-lot pavement onto leaf-covered grass, ending in a bramble thicket under trees
  path_length_m: 18
  ground:
    - {class: pavement, length_m: 8}
    - {class: grass-leaves}
  above_ground: {class: bramble, depth_m: 6, width_m: 14}
  patches:
    - {class: grass-leaves, count: 2, min_offset_m: 1.5, max_offset_m: 9}
  off_path:
    - {class: treeBig, count: 4, min_offset_m: 3, max_offset_m: 9}
  terrain: {roughness_scale: 1.05, stem_density_scale: 1.0, moisture: 0.5}
