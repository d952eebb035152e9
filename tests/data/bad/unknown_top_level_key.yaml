# A top-level key the schema does not know.
seed: 3
locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
robot: lagr
