rgbdlab_add_test(world_model_test DEPS rgbdlab::sim_world)
# tests/sim/sensors and tests/sim/robot are added by tests/CMakeLists.txt
rgbdlab_add_test(accelerometer_test DEPS rgbdlab::sim rgbdlab::slam_fusion)
