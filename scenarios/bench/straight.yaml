# Benchmark (tools/bench_trial.cc): a whole trial on a straight grass path ending at a tree line,
# waypoints every 10 m. The benchmark runs it as written (20 m) and with the path 10x longer
# (200 m, set in code: the scenario language keeps the thesis's path lengths, at most 40 m) to
# compare the peak memory of a short and a long trial (issue 12). Not a thesis locale.
name: straight
seed: 3
locale:
  id: straight
  description: a straight grass path ending at a tree line (memory benchmark)
  path_length_m: 20
  ground: [{class: grass}]
  above_ground: {class: treeBig}
  terrain: {behind_m: 2, ahead_m: 4, half_width_m: 4}
trial:
  waypoint_spacing_m: 10
  max_duration_s: 900
