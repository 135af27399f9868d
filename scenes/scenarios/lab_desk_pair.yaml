# lab_desk_pair.yaml -- paper 000, experiment I (Table I): a Kinect on the 90 cm desk of the lab
# takes two frames about 8 degrees apart in yaw; registration of the pair is scored against the
# true relative pose.
scene: ../lab_desk.yaml
seed: 1
rig:
  type: static
  # body poses (x forward, y left, z up); the Kinect looks along body x
  poses:
    - {xyz: [0.75, 0, 0.95], rpy_deg: [0, 0, -4]}
    - {xyz: [0.75, 0, 0.95], rpy_deg: [0, 0, 4]}
