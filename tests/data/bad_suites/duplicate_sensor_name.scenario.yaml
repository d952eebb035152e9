# Two sensors with the same name (they would write the same WAV file).
suite: duplicate_sensor_name.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
