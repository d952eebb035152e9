# A cheap locale of the evaluate tests: an 8 m path over two ground classes ending at a tree
# line, two IMU signals at the lowest master rate, no lidar or cameras.
name: val
seed: 33
suite: tiny_suite.yaml
locale:
  id: val
  path_length_m: 8
  ground: [{class: grass, length_m: 3}, {class: pavement}]
  above_ground: {class: treeBig}
  terrain: {behind_m: 2, half_width_m: 5}
lidar: {enabled: false}
cameras: {enabled: false}
proprio: {master_rate_hz: 8000}
