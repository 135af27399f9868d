# the Kinect v1 emulator
rgbdlab_add_library(sim_sensors
  SOURCES kinect_config.cpp kinect.cpp accelerometer.cpp
  DEPS rgbdlab::core rgbdlab::sim_world
  PRIVATE_DEPS embree TBB::tbb)
# sqrt need not set errno (the emulator never reads it): without this, every std::sqrt carries a
# branch to the library call, which keeps the per-lane loops from being vectorised; the results
# are the same IEEE values
target_compile_options(rgbdlab_sim_sensors PRIVATE -fno-math-errno)
