# A board with a negative ADC resolution.
suite: board_bits_negative.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
