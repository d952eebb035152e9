# The cheap base scenario of the sweep tests: a 4 m grass path ending at a tree line (two stops,
# the bumper ends it), one IMU signal at the lowest master rate, no lidar or cameras.
seed: 5
suite: tiny_suite.yaml
locale:
  id: tiny
  path_length_m: 4
  ground: [{class: grass}]
  above_ground: {class: treeBig}
  terrain: {behind_m: 2, half_width_m: 5}
lidar: {enabled: false}
cameras: {enabled: false}
proprio: {master_rate_hz: 8000}
