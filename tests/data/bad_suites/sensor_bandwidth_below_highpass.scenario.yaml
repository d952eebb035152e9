# A sensor's bandwidth override below its type's high-pass corner.
suite: sensor_bandwidth_below_highpass.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
