# A board with a negative sample rate.
suite: board_rate_negative.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
