name: "paper001_laptop"
fitted_to: "Table 5.14 (ICP) of paper001: every unit cost of devbox_2core.yaml (devbox_2core) times alpha = 4.135, fitted by least squares to the paper's registration times from the searched pairs of its ICP (T1: 39 registrations, 3.15e+05 pairs each: paper 1.18 s, modelled 0.62 s; T2: 39 registrations, 7.86e+05 pairs each: paper 0.76 s, modelled 1.55 s; T3: 39 registrations, 3.15e+05 pairs each: paper 1.15 s, modelled 0.62 s; T4: 39 registrations, 7.86e+05 pairs each: paper 0.78 s, modelled 1.55 s; T5: 39 registrations, 2.58e+05 pairs each: paper 1.6 s, modelled 0.508 s; T6: 39 registrations, 4.46e+05 pairs each: paper 1.16 s, modelled 0.878 s; T7: 39 registrations, 2.58e+05 pairs each: paper 1.68 s, modelled 0.508 s; T8: 39 registrations, 4.46e+05 pairs each: paper 1.26 s, modelled 0.878 s); RMS residual 0.758 s"
frame_ns: 1.37444e+08
pixel_ns: 497.044
filter_point_ns: 0
neighbour_search_ns: 26211.4
projective_pair_ns: 1238.35
searched_pair_ns: 1970.56
keypoint_ns: 279186
descriptor_comparison_ns: 0
ransac_test_ns: 0
map_point_ns: 0
loop_candidate_ns: 0
fit:
  frames: 8
  mean_ms: 1196.25
  rms_residual_ms: 757.848
  max_residual_ms: 1171.78
  r2: -4.98
