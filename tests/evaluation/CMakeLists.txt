rgbdlab_add_test(ate_test DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_test(rpe_test DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_test(metrics_json_test DEPS rgbdlab::evaluation_metrics)
# the ate and rpe subcommands, linked in directly so they are tested without the whole binary
rgbdlab_add_test(trajectory_commands_test DEPS rgbdlab::evaluation_metrics)
target_sources(trajectory_commands_test PRIVATE
  ${PROJECT_SOURCE_DIR}/apps/ate.cpp ${PROJECT_SOURCE_DIR}/apps/rpe.cpp ${PROJECT_SOURCE_DIR}/apps/args.cpp)
rgbdlab_add_test(map_score_test DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_test(sweep_spec_test DEPS rgbdlab::evaluation_sweep)
rgbdlab_add_test(sweep_runner_test DEPS rgbdlab::evaluation_sweep)
rgbdlab_add_test(evaluate_test DEPS rgbdlab::evaluation_evaluate)
# end to end through the real binary (skips while `rgbdlab run` is missing)
rgbdlab_add_test(sweep_command_test DEPS rgbdlab::evaluation_sweep)
target_compile_definitions(sweep_command_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(sweep_command_test rgbdlab)
# `rgbdlab evaluate` on a dataset the real binary simulates
rgbdlab_add_test(evaluate_sim_test DEPS rgbdlab::evaluation_evaluate)
target_compile_definitions(evaluate_sim_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(evaluate_sim_test rgbdlab)
