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
  # Short growth (bramble) on the strip next to the region (docs/locales.md: prior draws).
  brush:
    - {class: bramble, within: grass, fraction: 0.01, size_m: 1.69, density_per_m2: 4.1}
  terrain: {roughness_scale: 1.25, stem_density_scale: 0.89, moisture: 0.77}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): a field margin in spring: fresh blue-green
# growth, hazy bright sky.
cameras:
  appearance:
    vegetation_hue_shift_deg: -8
    vegetation_saturation: 1.2
    dead_grass: 0.04
    leaf_density: 0.3
    pavement_age: 0.4
    hay_on_pavement: 0
    exposure_ev: 0.1
    sun: {azimuth_deg: 170, elevation_deg: 50, color_rgb: [1.0, 0.98, 0.95], irradiance: 0.7}
    sky: {zenith_rgb: [0.50, 0.60, 0.80], horizon_rgb: [0.85, 0.88, 0.92], ambient: 0.6, haze_m: 250, treeline_deg: 3}
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 4.37}
