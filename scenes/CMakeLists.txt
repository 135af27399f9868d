rgbdlab_add_library(scenes
  SOURCES
    scene.cpp
    primitives.cpp
    textures.cpp
    mesh_io.cpp
    builders/humanoid.cpp
    builders/furniture.cpp
  DEPS rgbdlab::core)
# texture generation loops over millions of pixels: keep it optimised in Debug and sanitizer builds
# too, or loading the shipped scenes takes minutes there
set_source_files_properties(textures.cpp PROPERTIES COMPILE_OPTIONS "-O2")
