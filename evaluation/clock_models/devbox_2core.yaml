name: devbox_2core
fitted_to: "rgbdlab calibrate on the 2-core development machine while other builds loaded it (load average about 28): 142 frames of the shipped runs, least of 2 runs each, non-negative least squares"
frame_ns: 33238482.549384985
pixel_ns: 120.20152563154599
filter_point_ns: 0
neighbour_search_ns: 6338.784551128784
projective_pair_ns: 299.4737988601924
searched_pair_ns: 476.54649736838945
keypoint_ns: 67516.38840307595
descriptor_comparison_ns: 0
ransac_test_ns: 0
map_point_ns: 0
loop_candidate_ns: 0
fit:
  frames: 142
  mean_ms: 304.8113239929577
  rms_residual_ms: 39.4452344760558
  max_residual_ms: 148.18845606103815
  r2: 0.9418401949493784
