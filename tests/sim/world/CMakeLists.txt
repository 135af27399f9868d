rgbdlab_add_test(world_model_test DEPS rgbdlab::sim_world)
