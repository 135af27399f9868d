# sim libraries: world (Embree), sensors (Kinect v1), robot (Bullet), simulator.
# Each helper module adds its add_subdirectory line here once its folder builds.
add_subdirectory(world)
add_subdirectory(sensors)

# kinematic rigs (no physics)
rgbdlab_add_library(sim_rigs SOURCES rigs.cpp DEPS rgbdlab::core)
add_subdirectory(robot)

# the simulator: scenario + rig or robot + Kinect, stepped on an integer clock
rgbdlab_add_library(sim
  SOURCES scenario.cpp simulator.cpp
  DEPS rgbdlab::sim_rigs rgbdlab::sim_world rgbdlab::sim_sensors rgbdlab::sim_robot rgbdlab::scenes)
