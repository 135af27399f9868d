rgbdlab_add_test(config_io_test DEPS rgbdlab::core)
rgbdlab_add_test(trajectory_io_test DEPS rgbdlab::core)
rgbdlab_add_test(dataset_test DEPS rgbdlab::core)
rgbdlab_add_test(image_io_test DEPS rgbdlab::core)
