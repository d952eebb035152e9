# Two sensor types with the same name.
suite: duplicate_type_name.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
