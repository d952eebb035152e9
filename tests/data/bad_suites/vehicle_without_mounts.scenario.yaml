# A vehicle with no mount sites cannot carry the suite's sensors.
suite: vehicle_without_mounts.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
vehicle: {mounts: []}
