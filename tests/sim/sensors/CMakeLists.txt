# the Kinect v1 emulator: its config, each stage of a capture, and the whole sensor
rgbdlab_add_test(kinect_config_test DEPS rgbdlab::sim_sensors)
rgbdlab_add_test(kinect_noise_test DEPS rgbdlab::sim_sensors)
rgbdlab_add_test(kinect_test DEPS rgbdlab::sim_sensors opencv_imgproc opencv_calib3d)
