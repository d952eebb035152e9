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
  # Short growth (bramble) on the strip next to the region (docs/locales.md: prior draws).
  brush:
    - {class: bramble, within: grass, fraction: 0.07, size_m: 0.9, density_per_m2: 3.17}
  terrain: {roughness_scale: 1.22, stem_density_scale: 0.89, moisture: 0.74}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): a wood's edge late in a summer afternoon:
# yellowing rough grass, warm low sun from the side, dark woods behind.
cameras:
  appearance:
    vegetation_hue_shift_deg: 10
    vegetation_saturation: 0.85
    dead_grass: 0.3
    leaf_density: 0.4
    pavement_age: 0.4
    hay_on_pavement: 0
    exposure_ev: 0.4
    sun: {azimuth_deg: 250, elevation_deg: 25, color_rgb: [1.0, 0.85, 0.65], irradiance: 0.9}
    sky: {zenith_rgb: [0.35, 0.45, 0.70], horizon_rgb: [0.85, 0.80, 0.75], ambient: 0.35, backdrop_rgb: [0.03, 0.045, 0.025], treeline_deg: 9}
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 4.42}
