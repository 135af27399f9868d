rgbdlab_add_test(simulate_test DEPS rgbdlab::core)
target_compile_definitions(simulate_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(simulate_test rgbdlab)
