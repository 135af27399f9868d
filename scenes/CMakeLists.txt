rgbdlab_add_library(scenes SOURCES scene.cpp DEPS rgbdlab::core)
