rgbdlab_add_test(simulate_test DEPS rgbdlab::core)
target_compile_definitions(simulate_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(simulate_test rgbdlab)
rgbdlab_add_test(run_test DEPS rgbdlab::core)
target_compile_definitions(run_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(run_test rgbdlab)
# Corridor regression (ci/regression.yaml thresholds; ci/regression.sh runs one short 3DLM run).
add_test(NAME corridor_regression COMMAND bash ${PROJECT_SOURCE_DIR}/ci/regression.sh $<TARGET_FILE:rgbdlab>)
set_tests_properties(corridor_regression PROPERTIES TIMEOUT 900)
