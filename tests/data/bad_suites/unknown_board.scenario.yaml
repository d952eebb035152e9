# A sensor names a board the suite does not define.
suite: unknown_board.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
