# The suite file is empty.
suite: empty_suite_file.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
