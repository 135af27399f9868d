# rgbd_icp_random.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "random sampling": the baseline of the bionic filter. ICP input
# thinned by uniform random sampling (half the points, seeded), otherwise as rgbd_icp_raw.yaml.
type: rgbd_icp
rgbd_icp:
  input_filter: random
  random:
    ratio: 0.5
    seed: 0
  icp:
    # rgbdlab's ICP: point-to-plane, each source point paired with the reference frame's pixel
    # it projects to (KinectFusion's projective association), the feature inliers in the
    # objective (RGBD-ICP, feature_weight); `backend: pcl` with `association: kdtree` is PCL's
    # point-to-point ICP between the two thinned clouds, 5-10x slower.
    backend: fast
    metric: point_to_plane
    association: projective
    projective_window_px: 0
    max_correspondence_m: 0.05
  feature_weight: 0.05
