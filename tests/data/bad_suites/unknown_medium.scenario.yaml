# A type with a medium other than air or solid.
suite: unknown_medium.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
