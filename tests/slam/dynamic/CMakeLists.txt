rgbdlab_add_test(dynamic_stage_test DEPS rgbdlab::slam_dynamic)
rgbdlab_add_test(dnn_detector_test DEPS rgbdlab::slam_dynamic)
rgbdlab_add_test(geometric_detector_test DEPS rgbdlab::slam_dynamic rgbdlab::sim_sensors rgbdlab::scenes)
rgbdlab_add_test(appearance_detectors_test DEPS rgbdlab::slam_dynamic rgbdlab::sim_sensors rgbdlab::scenes)
