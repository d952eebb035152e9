# A sensor without its required board.
suite: sensor_missing_board.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
