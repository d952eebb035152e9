locale:
  id: sea2-11
  ground:
    - {class: pavement}
    - {class: grass, length_m: 6}
  above_ground: {class: vegSoft}
