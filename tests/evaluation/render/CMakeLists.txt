# the headless renderer (evaluation/render/) and `rgbdlab render` through the real binary
rgbdlab_add_test(map_picture_test DEPS rgbdlab::evaluation_render)
target_compile_definitions(map_picture_test PRIVATE RGBDLAB_BINARY="$<TARGET_FILE:rgbdlab>")
add_dependencies(map_picture_test rgbdlab)
