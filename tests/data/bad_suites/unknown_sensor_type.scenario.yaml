# A sensor names a type the suite does not define.
suite: unknown_sensor_type.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
