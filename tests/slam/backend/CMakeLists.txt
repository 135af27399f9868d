rgbdlab_add_test(pose_graph_test DEPS rgbdlab::slam_backend)
rgbdlab_add_test(loop_closure_test DEPS rgbdlab::slam_backend rgbdlab::sim_sensors rgbdlab::scenes)
rgbdlab_add_test(graph_backend_test
  DEPS rgbdlab::slam_backend rgbdlab::sim_sensors rgbdlab::scenes TBB::tbb)
