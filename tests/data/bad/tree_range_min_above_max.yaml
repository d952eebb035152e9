locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: treeBig}
classes:
  treeBig:
    trunk_radius_m: [0.35, 0.18]
