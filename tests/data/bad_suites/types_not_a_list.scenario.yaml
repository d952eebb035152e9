# A suite whose types are a mapping instead of a list.
suite: types_not_a_list.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
