# A suite with a tab in its indentation.
suite: suite_invalid_yaml.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
