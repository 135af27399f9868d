# one Google Benchmark binary per file: rgbdlab_add_benchmark(NAME DEPS ...)
rgbdlab_add_benchmark(evaluation_benchmark DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_benchmark(robot_benchmark DEPS rgbdlab::sim_robot)
rgbdlab_add_benchmark(registration_benchmark DEPS rgbdlab::slam_registration rgbdlab::slam_filters GTest::gtest)
