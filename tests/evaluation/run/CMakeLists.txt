# the run loop as a library (evaluation/run/); simulates a few frames of a scenario of scenes/
rgbdlab_add_test(run_loop_test DEPS rgbdlab::evaluation_run)
# the modelled clock: its model file and fit, the pipeline's work counts, drops under load
rgbdlab_add_test(clock_model_test DEPS rgbdlab::evaluation_run)
