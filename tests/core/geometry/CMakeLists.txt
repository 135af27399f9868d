rgbdlab_add_test(kd_tree_test DEPS rgbdlab::geometry)
rgbdlab_add_test(cell_table_test DEPS rgbdlab::geometry)
rgbdlab_add_test(gate_distance_test DEPS rgbdlab::geometry)
rgbdlab_add_test(embree_scene_test DEPS rgbdlab::geometry embree)
