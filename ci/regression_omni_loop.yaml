# ci/regression_omni_loop.yaml -- thresholds of the omni-loop regression check (ci/regression.sh,
# ctest omni_loop_regression): the first 900 frames (30 s, about a quarter of the loop) of paper
# 000's experiment III, the omni robot circling the large lab, mapped by the bionic pipeline with
# the back end. Paths are relative to the repository root; see ci/regression_corridor_walk.yaml
# for how the thresholds are kept.
run:
  scenario: scenes/scenarios/lab_large_omni_loop.yaml
  pipeline: slam/configs/rgbd_slam_bionic.yaml
  frames: 900
thresholds:                          # metrics.json fields, dotted
  ate.rmse_m:             {max: 0.021, measured: 0.0141653}   # +50 %
  map.fscore:             {min: 0.68, measured: 0.75521}   # -10 %
  decisions.accepted_pct: {min: 95, measured: 100.0}
