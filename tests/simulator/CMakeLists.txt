rgbdlab_add_test(rigs_test DEPS rgbdlab::sim_rigs)
