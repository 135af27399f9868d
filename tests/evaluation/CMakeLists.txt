rgbdlab_add_test(ate_test DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_test(rpe_test DEPS rgbdlab::evaluation_metrics)
