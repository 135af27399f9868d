rgbdlab_add_test(builders_test DEPS rgbdlab::scenes)
