# A misspelt key in a sensor.
suite: unknown_sensor_key.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
