# robots: P3-DX (Bullet) and omni base, encoders, odometry, localizer, path follower
rgbdlab_add_library(sim_robot
  SOURCES
    robot_config.cpp
    kinematics.cpp
    path_follower.cpp
    odometry.cpp
    speed_stats.cpp
    robot_rig.cpp
  DEPS rgbdlab::core Eigen3::Eigen
  PRIVATE_DEPS rgbdlab::bullet)
