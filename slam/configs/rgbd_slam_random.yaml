# rgbd_slam_random.yaml -- rgbd_icp_random.yaml with the back end (pose graph, loop closure): paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "random sampling": the baseline of the bionic filter. ICP input
# thinned by uniform random sampling (half the points, seeded), otherwise as rgbd_icp_raw.yaml.
type: rgbd_icp
rgbd_icp:
  input_filter: random
  random:
    ratio: 0.5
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
