# rgbd_icp_raw.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "original": ORB features + RANSAC give the initial guess, then
# frame-to-frame ICP on the whole back-projected cloud; keyframes fused into a 2 cm voxel map.
# Every other key keeps its default (see RESULT/pipeline.yaml for all of them).
type: rgbd_icp
rgbd_icp:
  input_filter: none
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
