# A board with a zero sample rate.
suite: board_rate_zero.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
