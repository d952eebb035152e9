# wood1-7: to be written
