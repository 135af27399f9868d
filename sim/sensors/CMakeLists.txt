# the Kinect v1 emulator
rgbdlab_add_library(sim_sensors
  SOURCES kinect_config.cpp kinect_noise.cpp kinect_ray_packets.cpp kinect_projector_shadow.cpp
    kinect_ir_rays.cpp kinect_edge_effects.cpp kinect_depth_formation.cpp kinect_registration.cpp
    kinect_rgb_camera.cpp kinect.cpp accelerometer.cpp
  DEPS rgbdlab::core rgbdlab::sim_world
  PRIVATE_DEPS embree TBB::tbb)
# sqrt need not set errno (the emulator never reads it): without this, every std::sqrt carries a
# branch to the library call, which keeps the per-lane loops from being vectorised; the results
# are the same IEEE values
target_compile_options(rgbdlab_sim_sensors PRIVATE -fno-math-errno)
