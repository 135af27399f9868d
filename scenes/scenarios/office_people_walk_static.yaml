# office_people_walk_static.yaml -- office_people_walk.yaml with nobody in the room: the same path
# through the same office, its people taken out (dynamic_objects: false), the baseline of paper
# 002's Table II and of the map scores.
scene: ../office_people.yaml
seed: 1
dynamic_objects: false
rig:
  type: trajectory
  waypoints:
    - {t_s: 0, T_world_body: {xyz: [-3.4, -1.6, 1.3], rpy_deg: [0, 0, 20]}}
    - {t_s: 4, T_world_body: {xyz: [-3.3, 0, 1.3], rpy_deg: [0, 0, 0]}}
    - {t_s: 8, T_world_body: {xyz: [-3.4, 1.6, 1.3], rpy_deg: [0, 0, -25]}}
    - {t_s: 12, T_world_body: {xyz: [-2.7, 2.1, 1.3], rpy_deg: [0, 0, -40]}}
