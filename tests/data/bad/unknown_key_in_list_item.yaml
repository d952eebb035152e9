# Misspelt key inside a list element.
locale:
  id: sea2-11
  path_length_m: 16
  ground:
    - {class: pavement, lenght_m: 6}
    - {class: grass}
  above_ground: {class: vegSoft}
