name: wood1-7
seed: 7
