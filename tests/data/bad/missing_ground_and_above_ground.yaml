locale:
  id: wood1-7
