# rgbd_icp_bionic.yaml -- paper 000 (Fast RGBD-ICP with a bionic vision depth perception model),
# experiment I, Table I row "bionic vision depth perception model": ICP input thinned by the
# gradient filter h(d) = 1 - (d / 4.096)^2 on (1.22, 3.81) m in 3 bands (eqs. 4-7), otherwise as
# rgbd_icp_raw.yaml.
type: rgbd_icp
rgbd_icp:
  input_filter: bionic
  bionic:
    beta_m: 4.096
    a_m: 1.22
    b_m: 3.81
    num_bands: 3
    seed: 0
  icp:
    backend: pcl
    max_correspondence_m: 0.05
