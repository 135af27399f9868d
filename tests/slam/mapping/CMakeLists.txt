rgbdlab_add_test(decision_rule_test DEPS rgbdlab::slam_mapping)
rgbdlab_add_test(voxel_map_test DEPS rgbdlab::slam_mapping)
rgbdlab_add_test(mapper_3dlm_test DEPS rgbdlab::slam_mapping)
rgbdlab_add_test(occupancy_map_test DEPS rgbdlab::slam_pipeline octomap)
