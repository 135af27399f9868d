# corridor_walk.yaml -- a scripted walk down the corridor of paper 001 (the default scenario of
# ci/demo.sh): a Kinect carried at 1.2 m along the corridor past doors and posters at about
# 0.8 m/s, then turning left to look into the side room.
scene: ../corridor.yaml
seed: 1
rig:
  type: trajectory
  waypoints:
    - {t_s: 0, T_world_body: {xyz: [14, -0.2, 1.2], rpy_deg: [0, 0, 0]}}
    - {t_s: 8, T_world_body: {xyz: [20.5, -0.2, 1.2], rpy_deg: [0, 0, 0]}}
    - {t_s: 11, T_world_body: {xyz: [21.5, 0.2, 1.2], rpy_deg: [0, 0, 90]}}
