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
    backend: pcl
    max_correspondence_m: 0.05
