locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
physics:
  solver_iterations: 1.5
