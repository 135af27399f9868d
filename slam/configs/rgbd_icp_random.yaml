# rgbd_icp_random.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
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
