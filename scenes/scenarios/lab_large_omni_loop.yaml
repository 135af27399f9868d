# lab_large_omni_loop.yaml -- paper 000, experiment III: the three-omni-wheel robot with its Kinect
# 33 cm above the floor circles the 10.5 m x 6 m laboratory at about 0.2 m/s, once round the
# central island (the rectangle with corners (+-3.8, +-1.9), arcs of 0.6 m at the corners, 22 m).
scene: ../lab_large.yaml
seed: 1
frames: 0  # until the loop is closed
sensor:
  acquisition_hz: 30
rig:
  type: robot
robot:
  type: omni
  max_linear_mps: 0.2   # paper 000: "about 0.2 m/s"
  max_angular_dps: 30   # 0.2 m/s on a 0.6 m arc needs 19 deg/s
  path:
    - {x_m: -3.8, y_m: -1.9}                                 # start, heading +x
    - {x_m: 3.8, y_m: -1.9, turn: arc, arc_radius_m: 0.6}
    - {x_m: 3.8, y_m: 1.9, turn: arc, arc_radius_m: 0.6}
    - {x_m: -3.8, y_m: 1.9, turn: arc, arc_radius_m: 0.6}
    - {x_m: -3.8, y_m: -1.9, use_yaw: true, yaw_deg: 0}      # back at the start, facing +x
  localizer:
    enabled: false  # paper 000 has no localizer
