# rgbdlab dataset calibration (INTERFACE.md)
ir_intrinsics:
  width: 640
  height: 480
  fx: 594.21
  fy: 591.04
  cx: 339.31
  cy: 242.74
rgb_intrinsics:
  width: 640
  height: 480
  fx: 529.22
  fy: 525.56
  cx: 328.94
  cy: 267.48
depth_scale: 5000
depth_registered: true
T_rgb_ir:
  xyz: [-0.01999, 0.00074, 0.01092]
  quaternion: [0, 0, 0, 1]
T_base_camera:
  xyz: [-0.01092, -0.01999, 0.00074]
  quaternion: [0.5, -0.5, 0.5, -0.5]
