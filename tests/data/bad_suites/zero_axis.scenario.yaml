# A solid sensor with the zero vector as its axis.
suite: zero_axis.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
