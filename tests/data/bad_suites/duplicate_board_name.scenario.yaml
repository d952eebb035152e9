# Two boards with the same name.
suite: duplicate_board_name.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
