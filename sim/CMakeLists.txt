# sim libraries: world (Embree), sensors (Kinect v1), robot (Bullet), simulator.
# Each helper module adds its add_subdirectory line here once its folder builds.
add_subdirectory(world)
add_subdirectory(sensors)

# kinematic rigs (no physics)
rgbdlab_add_library(sim_rigs SOURCES rigs.cpp DEPS rgbdlab::core)
