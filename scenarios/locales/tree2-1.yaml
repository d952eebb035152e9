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
  # Leaf drifts on the pavement (docs/locales.md: prior draws).
  inclusions:
    - {class: grass-leaves, within: pavement, fraction: 0.01, size_m: 0.98}
  terrain: {roughness_scale: 1.05, stem_density_scale: 1.13, moisture: 0.77}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): an autumn park path: old grey cracked
# asphalt strewn with hay, thick leaf litter, low warm sun and long shadows.
cameras:
  appearance:
    vegetation_hue_shift_deg: 12
    vegetation_saturation: 0.8
    dead_grass: 0.3
    leaf_density: 0.6
    pavement_age: 0.8
    hay_on_pavement: 0.35
    exposure_ev: 0.3
    sun: {azimuth_deg: 220, elevation_deg: 18, color_rgb: [1.0, 0.80, 0.60], irradiance: 1.0}
    sky: {zenith_rgb: [0.30, 0.42, 0.75], horizon_rgb: [0.90, 0.82, 0.72], ambient: 0.4, treeline_deg: 6}
    classes:
      grass-leaves: {color_hsv: [40, 0.75, 0.62]}  # dry yellow-orange leaves
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 3.52}
