# remove: true drops a default mount; there is no default 'tailgate'.
locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  mounts:
    - {name: tailgate, remove: true}
