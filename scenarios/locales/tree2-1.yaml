# tree2-1 (thesis Table 3.5): pavement, then leaf-covered grass, ending at a big tree. Previous locale.
name: tree2-1
seed: 201
locale:
  id: tree2-1
  role: previous
  description: a park path onto leaf-covered grass under a line of big trees
  path_length_m: 16
  ground:
    - {class: pavement, length_m: 7}
    - {class: grass-leaves}
  above_ground: {class: treeBig, depth_m: 8, width_m: 16}
  patches:
    - {class: grass-leaves, count: 3, min_offset_m: 1.5, max_offset_m: 9}
  terrain: {roughness_scale: 1.0, moisture: 0.5}
