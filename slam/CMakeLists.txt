# slam libraries
