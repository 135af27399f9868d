# Paper 000 (Fast RGBD-ICP with a bionic vision depth perception model), experiment II, Table II
# ("Contrast of scan results in three conditions", crosswise dynamic scanning): the Kinect on a
# servo on the lab desk turns 90 deg at 45, 30 and 15 deg/s while RGBD SLAM runs with the whole
# cloud ("original"), random sampling and the bionic filter. Run in real time (frames that arrive
# while the pipeline is busy are dropped), as the paper's "no enough time to registrate", on the
# modelled clock of the paper's laptop (evaluation/clock_models/paper000_laptop.yaml: each frame
# costs its counted work at unit costs fitted to the paper's Table I times), so that the same
# frames are dropped on any machine. Three seeds (sensor noise) per point.
# Paper's integrity: 45 deg/s < 50 % (original), > 50 % (random, bionic); 30 deg/s 70 / 80 / 90 %;
# 15 deg/s > 95 % for all three. Articulation (sharpness): average / good / distinction.
#   rgbdlab sweep evaluation/studies/paper000_turntable.yaml -o out/sweeps/paper000_turntable -j 2
name: paper000_turntable
scenarios:
  - ../../scenes/scenarios/lab_turntable_45.yaml
  - ../../scenes/scenarios/lab_turntable_30.yaml
  - ../../scenes/scenarios/lab_turntable_15.yaml
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/rgbd_icp_random.yaml
  - ../../slam/configs/rgbd_icp_bionic.yaml
realtime: true
clock: modelled
clock_model: ../clock_models/paper000_laptop.yaml
seeds: [1, 2, 3]
timeout_s: 3600
