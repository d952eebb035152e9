# Several problems in one suite: all are reported, in file order.
suite: several_errors.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
