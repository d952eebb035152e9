locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
proprio:
  air:
    wind_corner_hz: 200
