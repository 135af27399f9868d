# lab_turntable_30.yaml -- paper 000, experiment II (Table II): the Kinect on a servo on the
# 90 cm desk turns 90 degrees in yaw at 30 deg/s (crosswise dynamic scanning), 30 frames/s.
scene: ../lab_desk.yaml
seed: 1
rig:
  type: turntable
  turntable:
    T_world_base: {xyz: [0.75, 0, 0.95], rpy_deg: [0, 0, 0]}
    start_yaw_deg: -45
    sweep_deg: 90
    rate_dps: 30
    ramp_s: 0.2
    hold_s: 0.2
