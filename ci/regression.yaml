# ci/regression.yaml -- thresholds of the corridor regression check (ci/regression.sh, ctest
# corridor_regression). One short, deterministic (non-realtime) run of paper 001's corridor study:
# the P3-DX at T5's 0.1 m/s / 20 deg/s / 2 fps along A-B for the first 20 clouds (10 s, about 1 m),
# mapped by the ICP-only 3DLM pipeline. Paths are relative to the repository root.
#
# Each threshold is a margin beyond the value measured when it was set (`measured`, 2026-12-13,
# commit 6c7848e, build/bin/rgbdlab in Release); the run is deterministic (two runs gave identical
# trajectory.txt, map.ply and metrics apart from timing), so the margins absorb changes of
# compiler / library floating point and small simulator changes, not run-to-run noise. When a
# change improves a metric on purpose, move the threshold and the measured value together, with
# the reason in the commit.
# Runtime of ci/regression.sh: 31-36 s alone on the loaded 2-core development machine (about
# 1.8 s per frame), 77 s under ctest while a 2-job sweep ran beside it; ctest TIMEOUT is 900 s.
run:
  scenario: scenes/scenarios/corridor_3dlm.yaml
  pipeline: slam/configs/3dlm_icp.yaml
  frames: 20
  set: [sensor.acquisition_hz=2, robot.max_linear_mps=0.1, robot.max_angular_dps=20]
thresholds:                          # metrics.json fields, dotted
  ate.rmse_m:             {max: 0.027, measured: 0.017788}   # +50 %
  integrity:              {min: 0.23, measured: 0.259007}    # -11 %
  decisions.accepted_pct: {min: 90, measured: 100.0}         # at most 2 of 20 clouds not accepted
