# The suite places a sensor on a mount site the vehicle does not have.
suite: unknown_mount_site.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
