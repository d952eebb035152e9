# Unreadable values in the suite are reported once, without follow-on errors.
suite: unreadable_values_no_follow_on.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
