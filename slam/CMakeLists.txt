# slam libraries: PCL and OpenCV stay private (only .cpp files include them)
rgbdlab_add_library(slam_preprocess
  SOURCES preprocess/depth_to_cloud.cpp
  DEPS rgbdlab::core
  PRIVATE_DEPS TBB::tbb)

rgbdlab_add_library(slam_filters
  SOURCES
    filters/pass_through.cpp
    filters/voxel_grid.cpp
    filters/outlier_removal.cpp
    filters/mls.cpp
    filters/fpfh.cpp
    filters/random_sampling.cpp
    filters/bionic_filter.cpp
  DEPS rgbdlab::core
  PRIVATE_DEPS rgbdlab::geometry rgbdlab::pcl TBB::tbb)

rgbdlab_add_library(slam_registration
  SOURCES
    registration/rigid_fit.cpp
    registration/icp.cpp
    registration/icp_pcl.cpp
    registration/fast_icp.cpp
    registration/sac_ia.cpp
    registration/feature_alignment.cpp
    registration/rgbd_alignment.cpp
  DEPS rgbdlab::core rgbdlab::geometry rgbdlab::slam_filters rgbdlab::slam_preprocess
  PRIVATE_DEPS rgbdlab::pcl TBB::tbb opencv_core opencv_imgproc opencv_features2d)

# GCC 12 reports -Warray-bounds false positives inside PCL's inlined Eigen code
set_source_files_properties(registration/icp_pcl.cpp registration/sac_ia.cpp filters/mls.cpp
  filters/fpfh.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)

# mapping (voxel map, 3DLM mapper, OctoMap occupancy map; OctoMap stays private), odometry (RGB-D
# ICP) and the pipeline that composes them
rgbdlab_add_library(slam_mapping
  SOURCES
    mapping/frame_stats.cpp
    mapping/decision_rule.cpp
    mapping/voxel_map.cpp
    mapping/colorize.cpp
    mapping/filter_chain.cpp
    mapping/icp_stage.cpp
    mapping/sac_ia_stage.cpp
    mapping/mapper_3dlm.cpp
    mapping/occupancy_map.cpp
  DEPS rgbdlab::core rgbdlab::slam_preprocess rgbdlab::slam_filters rgbdlab::slam_registration
  PRIVATE_DEPS octomap)

rgbdlab_add_library(slam_odometry
  SOURCES odometry/rgbd_icp.cpp
  DEPS rgbdlab::slam_mapping
  PRIVATE_DEPS TBB::tbb)

# back end: keyframe pose graph, loop closure; Ceres stays private (only pose_graph.cpp includes it)
rgbdlab_add_library(slam_backend
  SOURCES backend/pose_graph.cpp backend/loop_closure.cpp backend/graph_backend.cpp
  DEPS rgbdlab::core rgbdlab::slam_odometry rgbdlab::slam_registration
  PRIVATE_DEPS Ceres::ceres)

# fusion: the EKF of paper 003 (coordinated-turn motion model, odometry, visual pose, accelerometer)
rgbdlab_add_library(slam_fusion
  SOURCES fusion/coordinated_turn.cpp fusion/ekf.cpp fusion/ekf_fusion.cpp
  DEPS rgbdlab::core)

# dynamic objects (paper 002): person detectors (OpenCV's Haar cascades, HOG + SVM, a CNN through
# OpenCV DNN; OpenCV stays private) and a geometric one, and their elimination before the mapper
rgbdlab_add_library(slam_dynamic
  SOURCES dynamic/appearance_detectors.cpp dynamic/geometric_detector.cpp dynamic/dynamic_stage.cpp
  DEPS rgbdlab::core rgbdlab::slam_registration
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_objdetect opencv_dnn)

rgbdlab_add_library(slam_pipeline
  SOURCES pipeline/pipeline.cpp
  DEPS rgbdlab::slam_mapping rgbdlab::slam_odometry rgbdlab::slam_backend rgbdlab::slam_fusion
    rgbdlab::slam_dynamic)

