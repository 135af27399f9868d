# The desk pair of paper 000, experiment I, with the ICP correspondence gate swept: how the
# registration error and time of the whole-cloud and bionic pipelines depend on it.
name: lab_desk_pair_icp_correspondence
scenarios: [../../scenes/scenarios/lab_desk_pair.yaml]
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/rgbd_icp_bionic.yaml
matrix:
  pipeline.rgbd_icp.alignment.gate_m: [0.02, 0.05, 0.1]
seeds: [1, 2]
timeout_s: 600
