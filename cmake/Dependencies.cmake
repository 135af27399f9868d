# Every third-party package comes from a Debian -dev package (ci/setup.sh). No FetchContent.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)                                   # Eigen3::Eigen
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d objdetect dnn)
find_package(yaml-cpp REQUIRED)                                               # yaml-cpp
find_package(nlohmann_json 3 REQUIRED)                                        # nlohmann_json::nlohmann_json
find_package(embree 3 REQUIRED)                                               # embree
find_package(TBB REQUIRED)                                                    # TBB::tbb
find_package(PNG REQUIRED)                                                    # PNG::PNG
find_package(SQLite3 REQUIRED)                                                # SQLite::SQLite3
find_package(Ceres REQUIRED)                                                  # Ceres::ceres (slam/backend only)
find_package(octomap REQUIRED)                                                # octomap (slam/mapping/occupancy_map.cpp only)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)                           # OpenGL::OpenGL, OpenGL::EGL (evaluation/render only)
if(RGBDLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)                                                # GTest::gtest_main
endif()
if(RGBDLAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                                            # benchmark::benchmark
  find_package(nanoflann QUIET)                                               # nanoflann::nanoflann (geometry_benchmark's baseline)
endif()

# PCL only in .cpp files of slam/ and in tests; its components that avoid VTK
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters features registration surface sample_consensus)

# Bullet ships variables with a relative include dir, in float and float64 flavours. We use float64,
# so BT_USE_DOUBLE_PRECISION must reach every translation unit that includes Bullet: link
# rgbdlab::bullet, never Bullet's libraries directly.
find_package(Bullet REQUIRED CONFIG)
add_library(rgbdlab_bullet INTERFACE)
add_library(rgbdlab::bullet ALIAS rgbdlab_bullet)
target_include_directories(rgbdlab_bullet SYSTEM INTERFACE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
target_compile_definitions(rgbdlab_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(rgbdlab_bullet INTERFACE
  BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)

# one wrapper target for PCL so its include flags and definitions stay in one place
add_library(rgbdlab_pcl INTERFACE)
add_library(rgbdlab::pcl ALIAS rgbdlab_pcl)
target_include_directories(rgbdlab_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(rgbdlab_pcl INTERFACE ${PCL_DEFINITIONS})
target_link_libraries(rgbdlab_pcl INTERFACE ${PCL_LIBRARIES})
