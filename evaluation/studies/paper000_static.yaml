# Paper 000 (Fast RGBD-ICP with a bionic vision depth perception model), experiment I, Table I
# ("Results of ICP process of three kinds of point cloud"): static registration of two frames
# taken by the Kinect on the 90 cm lab desk about 8 deg apart in yaw, with the ICP input as the
# whole cloud ("original"), random sampling and the bionic gradient filter. Paper's numbers
# (time s / iterations / percentage error %): original 72.14 / 29 / 1.4085, random
# 66.39 / 26 / 1.3002, bionic 53.04 / 21 / 1.1079.
#   rgbdlab sweep evaluation/studies/paper000_static.yaml -o out/sweeps/paper000_static -j 2
name: paper000_static
scenarios: [../../scenes/scenarios/lab_desk_pair.yaml]
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/rgbd_icp_random.yaml
  - ../../slam/configs/rgbd_icp_bionic.yaml
seeds: [1, 2, 3]
timeout_s: 600
