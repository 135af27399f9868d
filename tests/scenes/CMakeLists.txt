rgbdlab_add_test(scene_test DEPS rgbdlab::scenes)
