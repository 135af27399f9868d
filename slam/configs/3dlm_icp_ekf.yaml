# 3dlm_icp_ekf.yaml -- 3dlm_icp.yaml (paper 001, ICP only) with paper 003's EKF as the pose prior:
# the filter's prediction for each cloud (wheel odometry through the coordinated-turn model, roll
# and pitch from the Kinect's accelerometer) replaces the localizer / wheel-odometry pose that ICP
# starts from. The trajectory and the map are 3DLM's; RESULT/covariance.csv keeps the filter.
# `--set fusion.visual=true` also feeds each accepted registration back into the filter as its
# visual pose; on corridor_3dlm that makes the prior follow ICP's own yaw drift (README).
type: 3dlm
mapper_3dlm:
  filters:
    pass_through: {axis: z, min_m: 0, max_m: 6}
    voxel_grid: {leaf_size_m: 0.02}
    outlier_removal: {mean_k: 50, stddev_mul: 1}
    mls_enabled: true
  registration: icp
  icp:
    backend: fast             # rgbdlab's AlignIcpFast: PCL's gates, stopping rules and fitness
    metric: point_to_point    # as PCL's SVD estimation (3DLM Table B.4)
    max_correspondence_m: 0.15
    max_iterations: 500
    transformation_epsilon: 1.0e-5
  decision:
    max_fitness: 0.01
    max_consecutive_rejections: 3
  map:
    voxel_size_m: 0.02
fusion:
  enabled: true
  wheel_odometry: true
  visual: false
  accelerometer: true
