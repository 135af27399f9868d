# one Google Benchmark binary per file: rgbdlab_add_benchmark(NAME DEPS ...)
rgbdlab_add_benchmark(evaluation_benchmark DEPS rgbdlab::evaluation_metrics rgbdlab::scenes)
rgbdlab_add_benchmark(sensor_benchmark DEPS rgbdlab::sim_sensors rgbdlab::scenes embree TBB::tbb)
rgbdlab_add_benchmark(registration_benchmark
  DEPS rgbdlab::slam_pipeline rgbdlab::slam_registration rgbdlab::slam_filters rgbdlab::sim GTest::gtest)
rgbdlab_add_benchmark(robot_benchmark DEPS rgbdlab::sim_robot)
rgbdlab_add_benchmark(pipeline_benchmark DEPS rgbdlab::slam_mapping)
rgbdlab_add_benchmark(backend_benchmark DEPS rgbdlab::slam_backend)
rgbdlab_add_benchmark(fusion_benchmark DEPS rgbdlab::slam_fusion)
