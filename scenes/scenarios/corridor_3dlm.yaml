# corridor_3dlm.yaml -- paper 001 (3DLM), chapter 5: the P3-DX with its Kinect drives the A-B-C-D
# path of Fig. 5.1 in the DAUIN corridor and back (31.4 m), while the localizer (corrected every
# 1.5 s) gives the pose prior and the dataset keeps f_Acq clouds per second.
#
# Path: A = (6.5, -0.2) heading +x; A-B straight past the column to B = (20.0, -0.2); B-C straight on
# and a left arc (r = 0.5 m) to C = (22.0, 0.3) facing the side room; C-D a quarter turn on the spot
# to D facing -x (almost only rotation); D-B a gentle S (r = 1 m) back to y = -0.2; B-A straight.
#
# Tests T1..T8 of Table 5.1 are overrides of this file, e.g. T6:
#   rgbdlab simulate corridor_3dlm.yaml -o T6 --set robot.max_linear_mps=0.2 \
#     --set robot.max_angular_dps=20 --set sensor.acquisition_hz=2
#   T1 0.1/20/1  T2 0.2/20/1  T3 0.1/40/1  T4 0.2/40/1  T5 0.1/20/2  T6 0.2/20/2  T7 0.1/40/2  T8 0.2/40/2
# (paper 001 recorded at 2 fps and dropped every other cloud for 1 fps; --set sensor.acquisition_hz=2
# with the 1 fps pipeline keeps that choice.) The Kinect tilt omega_k of Fig. 4.11 is
# robot.kinect_tilt_deg.
scene: ../corridor.yaml
seed: 1
frames: 0  # until the robot is back at A
sensor:
  acquisition_hz: 2  # f_Acq (Table 5.1: 1 or 2)
rig:
  type: robot
robot:
  type: p3dx
  max_linear_mps: 0.1    # v_Rovmax of T1 (Table 5.1: 0.1 or 0.2)
  max_angular_dps: 20    # v_Rotmax of T1 (Table 5.1: 20 or 40)
  kinect_tilt_deg: 0     # omega_k (Fig. 4.11)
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
