rgbdlab_add_test(trajectory_io_test DEPS rgbdlab::core)
rgbdlab_add_test(dataset_test DEPS rgbdlab::core)
rgbdlab_add_test(output_folder_test DEPS rgbdlab::core)
rgbdlab_add_test(image_io_test DEPS rgbdlab::core)
rgbdlab_add_test(accelerometer_io_test DEPS rgbdlab::core)
rgbdlab_add_test(ply_io_test DEPS rgbdlab::core rgbdlab::scenes)
rgbdlab_add_test(ply_reader_errors_test DEPS rgbdlab::core)
rgbdlab_add_test(dataset_export_test DEPS rgbdlab::core)
# the orbslam2 export read by Open3D (skipped where python3-open3d is not installed)
add_test(NAME dataset_export_open3d
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dataset_export_open3d_test.py
                 $<TARGET_FILE:rgbdlab> ${PROJECT_SOURCE_DIR}/scenes/scenarios/lab_desk_pair.yaml)
set_tests_properties(dataset_export_open3d PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
