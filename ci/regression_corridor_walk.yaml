# ci/regression_corridor_walk.yaml -- thresholds of the corridor-walk regression check
# (ci/regression.sh, ctest corridor_walk_regression): the demo's whole walk (331 frames, 11 s:
# 6.5 m down the corridor, then a 90 degree turn into the side room) mapped by paper 000's
# bionic pipeline with the back end. A front end that slides along the corridor's axis, or loses
# the turn, fails it. Paths are relative to the repository root.
#
# Each threshold is a margin beyond the value measured when it was set (`measured`, 2026-12-25,
# the target of measured points, Release); the run is
# deterministic, so the margins absorb compiler and library floating point and small simulator
# changes. When a change improves a metric on purpose, move the threshold and the measured value
# together, with the reason in the commit.
run:
  scenario: scenes/scenarios/corridor_walk.yaml
  pipeline: slam/configs/rgbd_slam_bionic.yaml
thresholds:                          # metrics.json fields, dotted
  ate.rmse_m:             {max: 0.021, measured: 0.0140126}   # +50 %
  map.fscore:             {min: 0.77, measured: 0.851573}   # -10 %
  decisions.accepted_pct: {min: 95, measured: 100.0}
