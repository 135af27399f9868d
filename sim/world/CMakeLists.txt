# the ray-casting world: Embree scenes (core/geometry) built from a scenes::Scene
rgbdlab_add_library(sim_world
  SOURCES world_model.cpp
  DEPS rgbdlab::core rgbdlab::geometry rgbdlab::scenes
  PRIVATE_DEPS embree)
