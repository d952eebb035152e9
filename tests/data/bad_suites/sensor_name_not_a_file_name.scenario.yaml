# A sensor name with a slash (it names the sensor's WAV file).
suite: sensor_name_not_a_file_name.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
