# A type whose high-pass corner lies above its bandwidth.
suite: highpass_above_bandwidth.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
