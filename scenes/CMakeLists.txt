rgbdlab_add_library(scenes
  SOURCES
    scene.cpp
    primitives.cpp
    textures.cpp
    mesh_io.cpp
    builders/humanoid.cpp
    builders/furniture.cpp
  DEPS rgbdlab::core)
