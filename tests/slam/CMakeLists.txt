rgbdlab_add_test(depth_to_cloud_test DEPS rgbdlab::slam_preprocess rgbdlab::slam_filters)
rgbdlab_add_test(filters_test DEPS rgbdlab::slam_filters rgbdlab::geometry rgbdlab::pcl TBB::tbb)
rgbdlab_add_test(icp_test DEPS rgbdlab::slam_registration rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
rgbdlab_add_test(sac_ia_test DEPS rgbdlab::slam_registration rgbdlab::slam_mapping)
rgbdlab_add_test(feature_alignment_test DEPS rgbdlab::slam_registration)
rgbdlab_add_test(pose_graph_test DEPS rgbdlab::slam_backend)
rgbdlab_add_test(rgbd_alignment_test
  DEPS rgbdlab::slam_registration rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
rgbdlab_add_test(loop_closure_test DEPS rgbdlab::slam_backend rgbdlab::sim_sensors rgbdlab::scenes)
rgbdlab_add_test(graph_backend_test
  DEPS rgbdlab::slam_backend rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
rgbdlab_add_test(occupancy_map_test DEPS rgbdlab::slam_pipeline octomap)
add_subdirectory(pipeline)
add_subdirectory(fusion)
