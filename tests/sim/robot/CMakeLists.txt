rgbdlab_add_test(robot_rig_test DEPS rgbdlab::sim_robot)
