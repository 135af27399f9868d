rgbdlab_add_test(icp_test DEPS rgbdlab::slam_registration rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
rgbdlab_add_test(sac_ia_test DEPS rgbdlab::slam_registration rgbdlab::slam_mapping)
rgbdlab_add_test(feature_alignment_test DEPS rgbdlab::slam_registration)
rgbdlab_add_test(rgbd_alignment_test
  DEPS rgbdlab::slam_registration rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
