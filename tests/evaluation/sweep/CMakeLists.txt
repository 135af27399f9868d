rgbdlab_add_test(sweep_spec_test DEPS rgbdlab::evaluation_sweep)
rgbdlab_add_test(sweep_runner_test DEPS rgbdlab::evaluation_sweep)
# `rgbdlab sweep` and `rgbdlab report` through the real binary
rgbdlab_add_test(sweep_command_test BINARY DEPS rgbdlab::evaluation_sweep)
