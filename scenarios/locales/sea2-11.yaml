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
  # Short growth (vegSoft) on the strip next to the region (docs/locales.md: prior draws).
  brush:
    - {class: vegSoft, within: grass, fraction: 0.03, size_m: 1.72, density_per_m2: 4.09}
  terrain: {roughness_scale: 0.93, stem_density_scale: 1.13, moisture: 0.31}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): a summer lawn at midday: lush saturated
# green, little dead grass, high sun, clear sky.
cameras:
  appearance:
    vegetation_hue_shift_deg: 0
    vegetation_saturation: 1.15
    dead_grass: 0.05
    leaf_density: 0.3
    pavement_age: 0.4
    hay_on_pavement: 0
    exposure_ev: 0.0
    sun: {azimuth_deg: 150, elevation_deg: 60, color_rgb: [1.0, 0.97, 0.92], irradiance: 1.0}
    sky: {zenith_rgb: [0.25, 0.42, 0.85], horizon_rgb: [0.70, 0.80, 0.95], ambient: 0.45, treeline_deg: 3}
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 5.36}
