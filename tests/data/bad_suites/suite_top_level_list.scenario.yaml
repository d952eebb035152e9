# A suite file holding a list instead of a mapping.
suite: suite_top_level_list.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
