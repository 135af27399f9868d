rgbdlab_add_test(coordinated_turn_test DEPS rgbdlab::slam_fusion)
rgbdlab_add_test(ekf_test DEPS rgbdlab::slam_fusion)
rgbdlab_add_test(ekf_fusion_test DEPS rgbdlab::slam_fusion)
rgbdlab_add_test(ekf_clone_test DEPS rgbdlab::slam_fusion)
