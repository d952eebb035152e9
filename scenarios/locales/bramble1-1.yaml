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
  # Leaf drifts on the pavement (docs/locales.md: prior draws).
  inclusions:
    - {class: grass-leaves, within: pavement, fraction: 0.05, size_m: 1.33}
  # Short growth (bramble) on the strip next to the region (docs/locales.md: prior draws).
  brush:
    - {class: bramble, within: grass-leaves, fraction: 0.09, size_m: 1.08, density_per_m2: 3.07}
  terrain: {roughness_scale: 1.04, stem_density_scale: 0.99, moisture: 0.28}  # prior draws, docs/locales.md
# Appearance (scenarios/camera_spec.h, sensors/camera.h): late autumn at a car park: newer dark
# asphalt with a little hay, deep leaf litter, faded grass, low sun, cool sky.
cameras:
  appearance:
    vegetation_hue_shift_deg: 18
    vegetation_saturation: 0.7
    dead_grass: 0.45
    leaf_density: 0.75
    pavement_age: 0.3
    hay_on_pavement: 0.05
    exposure_ev: 0.2
    sun: {azimuth_deg: 200, elevation_deg: 22, color_rgb: [1.0, 0.88, 0.75], irradiance: 0.95}
    sky: {zenith_rgb: [0.35, 0.50, 0.80], horizon_rgb: [0.80, 0.84, 0.90], ambient: 0.4, treeline_deg: 7}
    classes:
      grass-leaves: {color_hsv: [18, 0.60, 0.36]}  # wet dark red-brown leaves
# Proprioception of this locale (scenarios/proprio_spec.h, docs/proprio_model.md): the wind,
# drawn from the prior of docs/locales.md; every other proprio value stays at its default.
proprio:
  air: {wind_mps: 4.34}
