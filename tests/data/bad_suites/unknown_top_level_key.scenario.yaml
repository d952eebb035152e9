# A misspelt top-level section.
suite: unknown_top_level_key.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
