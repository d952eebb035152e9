# A suite without its required sensors list.
suite: missing_sensors_section.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
