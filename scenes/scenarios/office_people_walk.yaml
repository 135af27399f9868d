# office_people_walk.yaml -- paper 002: a Kinect carried at 1.3 m through the free end of the
# office of scenes/office_people.yaml (x = -3.6..-2.6) while its three people walk their loops in
# the middle of the room: across the room, then along the -x wall panning over the whole room,
# then into the door corner looking down the room's length, 12 s at 30 frames/s. The people
# enter and leave the view, near (1.5 m) and far (6 m), and the desks and chairs hide them in
# part. `--set dynamic_objects=false` is the same path with nobody in the room
# (office_people_walk_static.yaml).
scene: ../office_people.yaml
seed: 1
rig:
  type: trajectory
  waypoints:
    - {t_s: 0, T_world_body: {xyz: [-3.4, -1.6, 1.3], rpy_deg: [0, 0, 20]}}
    - {t_s: 4, T_world_body: {xyz: [-3.3, 0, 1.3], rpy_deg: [0, 0, 0]}}
    - {t_s: 8, T_world_body: {xyz: [-3.4, 1.6, 1.3], rpy_deg: [0, 0, -25]}}
    - {t_s: 12, T_world_body: {xyz: [-2.7, 2.1, 1.3], rpy_deg: [0, 0, -40]}}
