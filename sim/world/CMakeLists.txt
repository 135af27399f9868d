# the ray-casting world: Embree scenes built from a scenes::Scene
rgbdlab_add_library(sim_world
  SOURCES embree_scene.cpp world_model.cpp
  DEPS rgbdlab::core rgbdlab::scenes
  PRIVATE_DEPS embree)
