# An ADXL (500 Hz bandwidth) on an 800 Hz board: Nyquist is 400 Hz.
suite: bandwidth_above_nyquist.yaml
locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}
