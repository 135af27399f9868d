# the Kinect v1 emulator
rgbdlab_add_library(sim_sensors
  SOURCES kinect_config.cpp kinect.cpp
  DEPS rgbdlab::core rgbdlab::sim_world
  PRIVATE_DEPS embree TBB::tbb)
