# Every problem must be reported, in file order.
seed: 1.5
locale:
  id: wood1-7
  role: training
  path_lenght_m: 12
  ground:
    - {class: grass, length_m: -1}
    - {class: bush}
  above_ground: {class: grass, depth_m: 0}
trial:
  speed_mps: fast
  mallets: [{site: bumper-suite, time_s: 9}]
physics:
  solver_iterations: 0
