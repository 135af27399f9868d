# dyn_geometric_drop.yaml -- paper 002 (dynamic object elimination): rgbd_slam_bionic.yaml (the RGB-D
# front end with the back end, in the paper's RTAB-Map role) behind a person detector:
# rgbdlab's geometric detector, no appearance model: pixels nearer than the static surface an
# earlier registered frame saw along the same ray, beyond the Kinect's noise, grown into regions
# Elimination: a frame with a detection is dropped before the front end (paper 002, Fig. 4).
type: rgbd_icp
rgbd_icp:
  input_filter: bionic
  bionic:
    beta_m: 4.096
    a_m: 1.22
    b_m: 3.81
    num_bands: 3
    seed: 0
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
dynamic:
  enabled: true
  detector: geometric
  mode: drop
