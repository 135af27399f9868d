# ekf_vo.yaml -- paper 003 (EKF motion model for a Kinect-equipped mobile robot), vision with the
# motion model: the front end's pose corrects the coordinated-turn model, no wheel odometry.
# The state is (X, Y, Z, roll, pitch, yaw, v, omega) in the body frame of the first frame (z up);
# the model joins a constant-velocity translation with Gustafsson's discretised coordinated turn
# over each frame's sample time; every measurement is linear (y = C x + e). The visual front end
# is paper 000's RGB-D odometry on the whole cloud (no input filter; the paper's RGBDSLAM thins
# nothing), run in every ekf pipeline so that the maps compare: its keyframes enter the map at the
# filter's pose. `fusion.accelerometer: true` adds the Kinect's accelerometer (roll, pitch).
type: rgbd_icp
rgbd_icp:
  input_filter: none
  icp:
    association: projective
fusion:
  enabled: true
  wheel_odometry: false
  visual: true
  accelerometer: false
