# rgbd_slam_raw.yaml -- rgbd_icp_raw.yaml with the back end (pose graph, loop closure): paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "original": ORB features + RANSAC give the initial guess, then
# ICP of the whole back-projected cloud against the keyframe; keyframes fused into a 2 cm voxel map.
# Every other key keeps its default (see RESULT/pipeline.yaml for all of them).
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
