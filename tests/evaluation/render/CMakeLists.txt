# the headless renderer (evaluation/render/) and `rgbdlab render` through the real binary
rgbdlab_add_test(map_picture_test BINARY DEPS rgbdlab::evaluation_render)
