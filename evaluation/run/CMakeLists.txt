# the run loop as a library: a FrameSource through a pipeline, the result in memory and its metrics;
# the simulator as a FrameSource writing its dataset folder; the result and run folders
rgbdlab_add_library(evaluation_run
  SOURCES
    calibrate.cpp
    clock_model.cpp
    preview.cpp
    simulator_source.cpp
    result_folder.cpp
    run_loop.cpp
    run_folder.cpp
  DEPS rgbdlab::core rgbdlab::sim rgbdlab::slam_pipeline rgbdlab::evaluation_evaluate
  PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs)
# meta.json and run.json record the release, and a reused dataset must be of the same one
target_compile_definitions(rgbdlab_evaluation_run PRIVATE RGBDLAB_VERSION="${PROJECT_VERSION}")
