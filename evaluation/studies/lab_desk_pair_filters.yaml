# Paper 000, experiment I (Table I) in miniature: the desk pair registered with the whole cloud
# ("original"), random sampling and the bionic depth filter, three noise seeds each.
name: lab_desk_pair_filters
scenarios: [../../scenes/scenarios/lab_desk_pair.yaml]
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/rgbd_icp_random.yaml
  - ../../slam/configs/rgbd_icp_bionic.yaml
seeds: [1, 2, 3]
timeout_s: 600
