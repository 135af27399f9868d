# Paper 002 (dynamic object elimination before mapping): every detector that runs without
# downloaded weights (Haar cascades, HOG, the geometric detector) with each elimination mode
# (drop the frame, as the paper; mask the detection, its suggested next step), and no
# elimination (rgbd_slam_bionic), on the office walk with its three people and on the same path
# with nobody there. Compare metrics.json `dynamic` (Table I: frame accuracy, detector ms, mAP at
# IoU 0.5) and the map (Table II: points; ghost points, precision, recall) and the ATE. The dnn
# pipelines need yolov3-tiny.cfg / .weights (README) and are left out.
#   rgbdlab sweep evaluation/studies/paper002_dynamic.yaml -o out/sweeps/paper002_dynamic -j 2
name: paper002_dynamic
scenarios:
  - ../../scenes/scenarios/office_people_walk.yaml
  - ../../scenes/scenarios/office_people_walk_static.yaml
pipelines:
  - ../../slam/configs/rgbd_slam_bionic.yaml
  - ../../slam/configs/dyn_haar_drop.yaml
  - ../../slam/configs/dyn_haar_mask.yaml
  - ../../slam/configs/dyn_hog_drop.yaml
  - ../../slam/configs/dyn_hog_mask.yaml
  - ../../slam/configs/dyn_geometric_drop.yaml
  - ../../slam/configs/dyn_geometric_mask.yaml
seeds: [1]
timeout_s: 86400
