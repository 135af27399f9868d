# rgbd_icp_raw.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "original": ORB features + RANSAC give the initial guess, then
# frame-to-frame ICP on the whole back-projected cloud; keyframes fused into a 2 cm voxel map.
# Every other key keeps its default (see RESULT/pipeline.yaml for all of them).
type: rgbd_icp
rgbd_icp:
  input_filter: none
  icp:
    backend: pcl
    max_correspondence_m: 0.05
