rgbdlab_add_test(evaluate_test DEPS rgbdlab::evaluation_evaluate)
rgbdlab_add_test(loops_csv_test DEPS rgbdlab::evaluation_evaluate)
rgbdlab_add_test(covariance_csv_test DEPS rgbdlab::evaluation_evaluate)
rgbdlab_add_test(dynamic_csv_test DEPS rgbdlab::evaluation_evaluate)
# `rgbdlab evaluate` on a dataset the real binary simulates
rgbdlab_add_test(evaluate_sim_test BINARY DEPS rgbdlab::evaluation_evaluate)
