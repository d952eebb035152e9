# A sensor's bandwidth override above its board's Nyquist frequency.
suite: sensor_bandwidth_above_nyquist.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
