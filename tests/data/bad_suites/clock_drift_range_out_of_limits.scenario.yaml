# A drift range beyond what the board clock admits.
suite: clock_drift_range_out_of_limits.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
