# The work of 3DLM's ICP in each test of paper 001 (Table 5.1: T1..T8 are the cartesian product of
# these three keys), on the first 40 clouds of each: what fit_paper_preset.py paper001 fits the
# paper's Table 5.14 ICP times to. Not real time; the clock does not matter here.
#   rgbdlab sweep evaluation/clock_models/paper001_fit_runs.yaml -o out/sweeps/paper001_fit_runs -j 2
name: paper001_fit_runs
scenarios: [../../scenes/scenarios/corridor_3dlm.yaml]
pipelines: [../../slam/configs/3dlm_icp.yaml]
matrix:
  robot.max_linear_mps: [0.1, 0.2]
  robot.max_angular_dps: [20, 40]
  sensor.acquisition_hz: [1, 2]
set: [frames=40]
timeout_s: 3600
