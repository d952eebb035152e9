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
  terrain: {roughness_scale: 0.95, stem_density_scale: 1.23, moisture: 0.74}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): early autumn by a hedge: grass turning
# yellow with many dead blades, mid-morning sun.
cameras:
  appearance:
    vegetation_hue_shift_deg: 14
    vegetation_saturation: 0.9
    dead_grass: 0.35
    leaf_density: 0.4
    pavement_age: 0.4
    hay_on_pavement: 0
    exposure_ev: 0.2
    sun: {azimuth_deg: 120, elevation_deg: 35, color_rgb: [1.0, 0.93, 0.82], irradiance: 1.0}
    sky: {zenith_rgb: [0.30, 0.45, 0.80], horizon_rgb: [0.78, 0.82, 0.90], ambient: 0.45, treeline_deg: 4}
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 4.18}
