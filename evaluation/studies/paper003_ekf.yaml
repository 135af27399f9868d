# Paper 003 (EKF motion model for a Kinect-equipped mobile robot): its claim that fusing the
# coordinated-turn motion model with the Kinect gives a more accurate pose than odometry alone,
# and that the motion model makes the robot far less dependent on re-detectable landmarks (the
# paper shows no numbers). Per scene and seed: the visual front end alone (rgbd_icp_raw, paper
# 000's odometry on the whole cloud, the nearest to the paper's RGBDSLAM), the EKF on the wheels
# alone (ekf_odometry), on vision alone with the motion model (ekf_vo) and on both (ekf_fused).
# Scenes: the corridor of paper 001 as it is, the same corridor with its A-B stretch blank
# (landmarks scarce), and the large lab loop of paper 000 (its omni-wheel robot strafes and turns
# on the spot, which the coordinated-turn model does not describe). Wheel slip and wheel-radius
# errors of the robot models stay on. Compare ATE, RPE, NEES / NIS with their 95 % bounds and the
# share of frames whose visual pose was not applied.
#   rgbdlab sweep evaluation/studies/paper003_ekf.yaml -o out/sweeps/paper003_ekf -j 2
name: paper003_ekf
scenarios:
  - ../../scenes/scenarios/corridor_3dlm.yaml
  - ../../scenes/scenarios/corridor_3dlm_blank.yaml
  - ../../scenes/scenarios/lab_large_omni_loop.yaml
pipelines:
  - ../../slam/configs/rgbd_icp_raw.yaml
  - ../../slam/configs/ekf_odometry.yaml
  - ../../slam/configs/ekf_vo.yaml
  - ../../slam/configs/ekf_fused.yaml
seeds: [1, 2]
timeout_s: 86400
