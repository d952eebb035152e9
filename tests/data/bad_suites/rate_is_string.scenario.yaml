# A board's sample rate given as text.
suite: rate_is_string.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
