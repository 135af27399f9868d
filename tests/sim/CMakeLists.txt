rgbdlab_add_test(world_model_test DEPS rgbdlab::sim_world)
rgbdlab_add_test(kinect_config_test DEPS rgbdlab::sim_sensors)
rgbdlab_add_test(kinect_noise_test DEPS rgbdlab::sim_sensors)
rgbdlab_add_test(kinect_test DEPS rgbdlab::sim_sensors opencv_imgproc opencv_calib3d)
# tests/sim/robot is added by tests/CMakeLists.txt
rgbdlab_add_test(accelerometer_test DEPS rgbdlab::sim rgbdlab::slam_fusion)
