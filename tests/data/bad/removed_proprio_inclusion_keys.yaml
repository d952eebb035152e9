locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  pavement: {inclusion_class: grass-leaves, inclusion_fraction: 0.1}
