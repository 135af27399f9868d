# Paper 000 (Fast RGBD-ICP with a bionic vision depth perception model), experiment III, section
# III.D "Global scanning test" (Fig. 13; the paper gives no table): the three-omni-wheel robot,
# Kinect 33 cm above the floor, circles the 10.5 m x 6 m laboratory at about 0.2 m/s with the
# whole cloud ("original"), random sampling and the bionic filter. The paper reports that the
# original and random runs "often jump out and interrupt mapping" while the bionic one "runs
# smoothly": compare accepted / dropped frames, ATE and integrity. Each filter runs with the
# front end alone (rgbd_icp_*) and with the back end (rgbd_slam_*: pose graph, loop closure).
# Long: 22 m at 30 frames/s.
#   rgbdlab sweep evaluation/studies/paper000_global.yaml -o out/sweeps/paper000_global -j 2
name: paper000_global
scenarios: [../../scenes/scenarios/lab_large_omni_loop.yaml]
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/rgbd_icp_random.yaml
  - ../../slam/configs/rgbd_icp_bionic.yaml
  - ../../slam/configs/rgbd_slam_raw.yaml
  - ../../slam/configs/rgbd_slam_random.yaml
  - ../../slam/configs/rgbd_slam_bionic.yaml
seeds: [1]
timeout_s: 86400
