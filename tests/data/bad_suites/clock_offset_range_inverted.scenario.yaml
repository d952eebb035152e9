# The range clock offsets are drawn from has its bounds swapped.
suite: clock_offset_range_inverted.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
