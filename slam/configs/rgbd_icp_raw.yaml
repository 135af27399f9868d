# rgbd_icp_raw.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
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
