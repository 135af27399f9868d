# rgbd_slam_ekf.yaml -- rgbd_slam_raw.yaml (paper 000's front end with the back end) with paper
# 003's EKF on the wheel odometry and the Kinect's accelerometer beside it: at each keyframe the
# filter clones its pose (stochastic cloning), and its camera motion since the keyframe before,
# with the covariance of that motion from the filter's joint covariance of the two poses, is a
# `fusion` edge of the pose graph beside the front end's own. The filter sees no vision
# (fusion.visual false) and the graph no raw wheel edges (backend.wheel_odometry false), so no
# measurement enters the graph twice. The graph is solved at each closure and once at the end.
type: rgbd_icp
rgbd_icp:
  input_filter: none
  # ICP of the thinned cloud against the current keyframe: rgbdlab's point-to-plane alignment,
  # each source point paired with the keyframe's pixel it projects to (KinectFusion's projective
  # association), coarse to fine, with the ORB inliers in the objective (RGBD-ICP), every term
  # weighted by the Kinect's depth noise. `icp: {backend: pcl, association: kdtree}` is PCL's
  # point-to-point ICP between the two thinned clouds instead, 5-10x slower.
  icp:
    association: projective
  alignment:
    gate_m: 0.05
    feature_weight: 1.0
# The back end: each keyframe a node of a pose graph, the odometry's relative poses its edges;
# loop closures between keyframes found by ORB matching against the keyframes near the estimate
# and a few random older ones, verified by RANSAC, ICP and consistency checks; Ceres optimises
# the graph (Cauchy loss on the closures) and the map is rebuilt at the optimised poses.
backend:
  enabled: true
fusion:
  enabled: true
  wheel_odometry: true
  visual: false
  accelerometer: true
