rgbdlab_add_test(depth_to_cloud_test DEPS rgbdlab::slam_preprocess)
rgbdlab_add_test(kd_tree_test DEPS rgbdlab::slam_search)
rgbdlab_add_test(filters_test DEPS rgbdlab::slam_filters rgbdlab::slam_search rgbdlab::pcl)
