# The scenario's suite key holds a list.
suite: [thesis19.yaml, extra.yaml]
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
