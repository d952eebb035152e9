locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
physics:
  timestep_s: 0.01
