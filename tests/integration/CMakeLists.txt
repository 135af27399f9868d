rgbdlab_add_test(simulate_test BINARY DEPS rgbdlab::core)
rgbdlab_add_test(run_test BINARY DEPS rgbdlab::core)
# Corridor regression (ci/regression.yaml thresholds; ci/regression.sh runs one short 3DLM run).
add_test(NAME corridor_regression COMMAND bash ${PROJECT_SOURCE_DIR}/ci/regression.sh $<TARGET_FILE:rgbdlab>)
set_tests_properties(corridor_regression PROPERTIES TIMEOUT 900)
# The rgbd_slam front end and back end end to end: the demo's corridor walk and a quarter of the
# omni loop (ci/regression_corridor_walk.yaml, ci/regression_omni_loop.yaml).
foreach(check corridor_walk omni_loop)
  add_test(NAME ${check}_regression COMMAND bash ${PROJECT_SOURCE_DIR}/ci/regression.sh
    $<TARGET_FILE:rgbdlab> ${PROJECT_SOURCE_DIR}/ci/regression_${check}.yaml)
  set_tests_properties(${check}_regression PROPERTIES TIMEOUT 900)
endforeach()
rgbdlab_add_test(bad_input_test BINARY DEPS rgbdlab::core)
# The committed paper000_static report against a rerun of its study (ci/check_report.sh):
# its deterministic numbers must come out to the printed digits.
add_test(NAME report_paper000_static COMMAND bash ${PROJECT_SOURCE_DIR}/ci/check_report.sh
  $<TARGET_FILE:rgbdlab> paper000_static)
set_tests_properties(report_paper000_static PROPERTIES TIMEOUT 900)
# the ate and rpe subcommands through the real binary
rgbdlab_add_test(trajectory_commands_test BINARY DEPS rgbdlab::evaluation_metrics)
rgbdlab_add_test(dynamic_run_test BINARY DEPS rgbdlab::core)
# a simulated run through the real libfreenect under fakenect (Debian libfreenect-bin)
rgbdlab_add_test(fakenect_test BINARY DEPS rgbdlab::core)
pkg_get_variable(freenect_libdir libfreenect libdir)
target_compile_definitions(fakenect_test PRIVATE FAKENECT_LIBDIR="${freenect_libdir}/fakenect")
