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
  # Short growth (bramble) on the strip next to the region (docs/locales.md: prior draws).
  brush:
    - {class: bramble, within: grass, fraction: 0.06, size_m: 1.04, density_per_m2: 7.15}
  terrain: {roughness_scale: 1.22, stem_density_scale: 0.87, moisture: 0.47}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): the same wood on an overcast day: flat
# light, muted colours, grey sky.
cameras:
  appearance:
    vegetation_hue_shift_deg: 6
    vegetation_saturation: 0.7
    dead_grass: 0.25
    leaf_density: 0.4
    pavement_age: 0.4
    hay_on_pavement: 0
    exposure_ev: 0.7
    sun: {azimuth_deg: 200, elevation_deg: 40, color_rgb: [0.95, 0.95, 0.97], irradiance: 0.3}
    sky: {zenith_rgb: [0.55, 0.58, 0.62], horizon_rgb: [0.76, 0.77, 0.79], ambient: 0.9, haze_m: 250, backdrop_rgb: [0.035, 0.045, 0.03], treeline_deg: 9}
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 3.91}
