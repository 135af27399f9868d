name: "paper000_laptop"
fitted_to: "Table I of paper000: every unit cost of devbox_2core.yaml (devbox_2core) times alpha = 152.4, fitted by least squares to the paper's registration times from the searched pairs of its ICP (rgbd_icp_raw: 43317 points x 29 iterations: paper 72.1 s, modelled 91.2 s; rgbd_icp_random: 21659 points x 26 iterations: paper 66.4 s, modelled 40.9 s; rgbd_icp_bionic: 19179 points x 21 iterations: paper 53 s, modelled 29.2 s); RMS residual 23 s"
frame_ns: 5.06394e+09
pixel_ns: 18312.9
filter_point_ns: 0
neighbour_search_ns: 965725
projective_pair_ns: 45625.4
searched_pair_ns: 72602.7
keypoint_ns: 1.02862e+07
descriptor_comparison_ns: 0
ransac_test_ns: 0
map_point_ns: 0
loop_candidate_ns: 0
fit:
  frames: 3
  mean_ms: 63856.7
  rms_residual_ms: 22951.6
  max_residual_ms: 25505
  r2: -7.23
