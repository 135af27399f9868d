# the one home of spatial code: nearest-neighbour search (k-d tree, cell table), cell grids and the
# RAII Embree scene with its ray and closest-point queries. Embree stays private: only .cpp files
# (and sim/sensors' internal headers) include core/geometry/embree_scene.hpp.
rgbdlab_add_library(geometry
  SOURCES kd_tree.cpp cell_table.cpp gate_distance.cpp embree_scene.cpp
  DEPS rgbdlab::core
  PRIVATE_DEPS embree)
