rgbdlab_add_test(pipeline_config_test DEPS rgbdlab::slam_pipeline)
rgbdlab_add_test(pipeline_fusion_test DEPS rgbdlab::slam_pipeline)
# `rgbdlab slam` through the real binary
rgbdlab_add_test(slam_command_test BINARY DEPS rgbdlab::core rgbdlab::slam_pipeline)
rgbdlab_add_test(dynamic_pipeline_test DEPS rgbdlab::slam_pipeline rgbdlab::sim_sensors rgbdlab::scenes)
