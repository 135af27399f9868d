rgbdlab_add_test(depth_to_cloud_test DEPS rgbdlab::slam_preprocess rgbdlab::slam_filters)
