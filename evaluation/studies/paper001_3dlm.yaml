# Paper 001 (3D Localised Mapping of indoor environments), chapter 5, Table 5.1 ("Combination of
# parameters used for 3D reconstruction of a corridor"): the P3-DX drives the corridor path
# A-B-C-D and back with v_Rovmax x v_Rotmax x f_Acq = {100, 200} mm/s x {20, 40} deg/s x
# {1, 2} fps, i.e. T1..T8, mapped with ICP only (Table 5.5) and SAC-IA + ICP (Table 5.4).
# Matrix order (last key fastest) gives, per pipeline, run order
#   0.1/20/1 T1, 0.1/20/2 T5, 0.1/40/1 T3, 0.1/40/2 T7, 0.2/20/1 T2, 0.2/20/2 T6, 0.2/40/1 T4,
#   0.2/40/2 T8.
# Compare decisions_{accepted,rejected,forced}_pct with Tables 5.4 / 5.5 and timing with Table 5.14.
#   rgbdlab sweep evaluation/studies/paper001_3dlm.yaml -o out/sweeps/paper001_3dlm -j 2
name: paper001_3dlm
scenarios: [../../scenes/scenarios/corridor_3dlm.yaml]
pipelines:
  - ../../slam/configs/3dlm_icp.yaml
  - ../../slam/configs/3dlm_sacia_icp.yaml
matrix:
  robot.max_linear_mps: [0.1, 0.2]
  robot.max_angular_dps: [20, 40]
  sensor.acquisition_hz: [1, 2]
seeds: [1]
timeout_s: 86400
