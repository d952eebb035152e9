locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
classes:
  grass:
    rolling_resistance: 0.9
