find_package(PkgConfig REQUIRED)
pkg_check_modules(freenect REQUIRED IMPORTED_TARGET libfreenect)
rgbdlab_add_library(core
  SOURCES
    types.cpp
    time.cpp
    consistency.cpp
    config_io.cpp
    io/file_io.cpp
    io/trajectory_io.cpp
    io/accelerometer_io.cpp
    io/ply_io.cpp
    io/image_io.cpp
    io/dataset.cpp
    io/dataset_export.cpp
    io/fakenect_dump.cpp
    io/freenect_source.cpp
    io/output_folder.cpp
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc Threads::Threads
  PRIVATE_DEPS PNG::PNG PkgConfig::freenect)
add_subdirectory(geometry)
