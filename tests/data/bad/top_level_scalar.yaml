wood1-7
