rgbdlab_add_test(rigs_test DEPS rgbdlab::sim_rigs)
add_subdirectory(world)
add_subdirectory(sensors)
add_subdirectory(robot)
