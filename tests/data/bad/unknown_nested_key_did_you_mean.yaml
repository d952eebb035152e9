# Misspelt nested section: 'terain' instead of 'terrain'.
locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
  terain:
    cell_m: 0.1
