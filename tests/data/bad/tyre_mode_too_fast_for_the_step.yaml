# A light, stiff tyre rings too fast for the 2 ms physics step on its stiff ground contact.
locale:
  id: wood1-7
  ground:
    - {class: grass}
  above_ground: {class: bramble}
vehicle:
  tyre_mass_kg: 0.2
  tyre_stiffness_n_per_m: 120000
