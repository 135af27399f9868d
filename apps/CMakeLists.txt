# the rgbdlab binary
