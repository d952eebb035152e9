# The scenario names a suite file that exists nowhere.
suite: missing_suite_file.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
