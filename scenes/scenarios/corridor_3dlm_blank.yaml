# corridor_3dlm_blank.yaml -- corridor_3dlm.yaml in scenes/corridor_blank.yaml: the same P3-DX, path,
# speeds and acquisition, in the corridor whose A-B stretch (x = 9..17 m) shows the camera only
# plain planes. Paper 003's scarce-landmark case: visual odometry loses its hold there while the
# wheels and the motion model carry on.
scene: ../corridor_blank.yaml
seed: 1
frames: 0  # until the robot is back at A
sensor:
  acquisition_hz: 2
rig:
  type: robot
robot:
  type: p3dx
  max_linear_mps: 0.1
  max_angular_dps: 20
  kinect_tilt_deg: 0
  path:
    - {x_m: 6.5, y_m: -0.2}                                  # A
    - {x_m: 22.0, y_m: -0.2, turn: arc, arc_radius_m: 0.5}   # past B, arc to C
    - {x_m: 22.0, y_m: 0.3, use_yaw: true, yaw_deg: 180}     # C, turn to D
    - {x_m: 21.0, y_m: 0.3, turn: arc, arc_radius_m: 1.0}    # D-B
    - {x_m: 20.0, y_m: -0.2, turn: arc, arc_radius_m: 1.0}   # B
    - {x_m: 6.5, y_m: -0.2}                                  # back at A
  localizer:
    enabled: true
    period_s: 1.5
