# office_people.yaml -- a furnished office in which three people walk, for paper 002 (dynamic object
# elimination): a Kinect watches the room while people cross its view, so that frames with people
# can be detected and dropped (or their pixels masked) before mapping.
#
# Coordinates: world frame, metres, z up, floor at z = 0. The room is centred on the origin:
# x = -4..4 (along the room), y = -3..3 (left = +y); ceiling at z = 2.8.
#
# Camera: free floor at the -x end, x = -3.7..-2.8, |y| < 1; e.g. a camera at (-3.4, 0, 1.2) looking
# +x sees the whole room and all three walkers. The people (ids 101-103, dynamic: true) walk
# looping paths at about 1 m/s in the middle of the room, x = -2..3, |y| < 1.6; each path ends
# with its first pose, so the loop is seamless.
#
# The framed portrait on the +y wall is an image that a Debian package installs
# (python-matplotlib-data, a dependency of python3-matplotlib in ci/setup.sh).

name: office_people
light_dir: [0.3, 0.2, -1]
ambient: 0.35

objects:

  # ---- shell ----
  - id: 1
    name: floor
    type: box
    size_m: [8.3, 6.3, 0.1]
    pose: {xyz: [0, 0, -0.05]}
    material: {color: [0.3, 0.32, 0.42], texture: {generator: carpet, seed: 2}, texture_scale_m: 1}
  - id: 2
    name: ceiling
    type: box
    size_m: [8.3, 6.3, 0.1]
    pose: {xyz: [0, 0, 2.85]}
    material: {color: [0.9, 0.9, 0.88], texture: {generator: noise, seed: 3, contrast: 0.1}, texture_scale_m: 2}
  - id: 3
    name: wall_px
    type: box
    size_m: [0.15, 6, 2.8]
    pose: {xyz: [4.075, 0, 1.4]}
    material: {texture: {generator: brick, seed: 4, cells: 16}, texture_scale_m: 2}
  - id: 4
    name: wall_nx
    type: box
    size_m: [0.15, 6, 2.8]
    pose: {xyz: [-4.075, 0, 1.4]}
    material: &wall {color: [0.86, 0.85, 0.8], texture: {generator: speckle, seed: 1, cells: 12}, texture_scale_m: 1.5}
  - id: 5
    name: wall_py
    type: box
    size_m: [8.3, 0.15, 2.8]
    pose: {xyz: [0, 3.075, 1.4]}
    material: *wall
  - id: 6
    name: wall_ny
    type: box
    size_m: [8.3, 0.15, 2.8]
    pose: {xyz: [0, -3.075, 1.4]}
    material: *wall

  # ---- furniture along the walls ----
  - id: 7
    name: desk_1
    type: desk
    size_m: [1.4, 0.7, 0.75]
    pose: {xyz: [-1.5, 2.65, 0]}
    material: &wood {color: [0.72, 0.52, 0.32], texture: {generator: wood, seed: 5}, texture_scale_m: 1}
  - id: 8
    name: monitor_1
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [-1.5, 2.8, 0.98]}
    material: &plastic {color: [0.12, 0.12, 0.14], texture: {generator: noise, seed: 6, size_px: 128, cells: 16, contrast: 0.5}, texture_scale_m: 0.3}
  - id: 9
    name: chair_1
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [-1.4, 2.05, 0], rpy_deg: [0, 0, 90]}
    material: &chair {color: [0.2, 0.25, 0.45], texture: {generator: carpet, seed: 7, size_px: 256, cells: 16}, texture_scale_m: 0.5}
  - id: 10
    name: desk_2
    type: desk
    size_m: [1.4, 0.7, 0.75]
    pose: {xyz: [0.5, 2.65, 0]}
    material: *wood
  - id: 11
    name: monitor_2
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [0.5, 2.8, 0.98]}
    material: *plastic
  - id: 12
    name: chair_2
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [0.6, 2.05, 0], rpy_deg: [0, 0, 82]}
    material: *chair
  - id: 13
    name: desk_3
    type: desk
    size_m: [1.4, 0.7, 0.75]
    pose: {xyz: [2.5, 2.65, 0]}
    material: *wood
  - id: 14
    name: monitor_3
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [2.5, 2.8, 0.98]}
    material: *plastic
  - id: 15
    name: chair_3
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [2.6, 2.05, 0], rpy_deg: [0, 0, 74]}
    material: *chair
  - id: 16
    name: shelf
    type: shelf
    size_m: [0.4, 1.6, 1.9]
    shelves: 4
    pose: {xyz: [3.8, 0.5, 0], rpy_deg: [0, 0, 180]}
    material: *wood
  - id: 17
    name: books_1
    type: box
    size_m: [0.25, 1.2, 0.28]
    pose: {xyz: [3.78, 0.5, 0.18]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 18
    name: books_2
    type: box
    size_m: [0.25, 1.05, 0.28]
    pose: {xyz: [3.78, 0.5, 0.55]}
    material: {color: [0.7, 0.2, 0.15], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 19
    name: books_3
    type: box
    size_m: [0.25, 0.9, 0.28]
    pose: {xyz: [3.78, 0.5, 0.92]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 20
    name: books_4
    type: box
    size_m: [0.25, 0.75, 0.28]
    pose: {xyz: [3.78, 0.5, 1.29]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 21
    name: cabinet
    type: box
    size_m: [0.5, 1, 1.1]
    pose: {xyz: [3.75, -1.6, 0.55]}
    material: {color: [0.6, 0.62, 0.65], texture: {generator: door, cells: 2, color_a: [0.6, 0.62, 0.65], color_b: [0.3, 0.3, 0.32]}, texture_fit: true}
  - id: 22
    name: meeting_table
    type: desk
    size_m: [1.2, 0.8, 0.72]
    pose: {xyz: [1, -2.4, 0]}
    material: *wood
  - id: 23
    name: sofa
    type: box
    size_m: [1.8, 0.8, 0.45]
    pose: {xyz: [-1.6, -2.55, 0.225]}
    material: {color: [0.5, 0.2, 0.2], texture: {generator: carpet, seed: 8, color_a: [0.5, 0.2, 0.2], color_b: [0.3, 0.1, 0.1]}, texture_scale_m: 0.5}
  - id: 24
    name: sofa_back
    type: box
    size_m: [1.8, 0.2, 0.45]
    pose: {xyz: [-1.6, -2.85, 0.675]}
    material: {color: [0.5, 0.2, 0.2], texture: {generator: carpet, seed: 9, color_a: [0.5, 0.2, 0.2], color_b: [0.3, 0.1, 0.1]}, texture_scale_m: 0.5}
  - id: 25
    name: plant_pot
    type: cylinder
    radius_m: 0.2
    height_m: 0.4
    pose: {xyz: [3.7, 2.7, 0.2]}
    material: {color: [0.65, 0.35, 0.2], texture: {generator: noise, seed: 11, size_px: 128, cells: 8, contrast: 0.5}, texture_scale_m: 0.5}
  - id: 26
    name: plant
    type: plant
    height_m: 1.4
    pose: {xyz: [3.7, 2.7, 0.3]}
    material: {color: [0.2, 0.5, 0.15], texture: {generator: noise, seed: 13, size_px: 256, cells: 24, color_a: [0.25, 0.55, 0.18], color_b: [0.08, 0.25, 0.06], contrast: 0.9}, texture_scale_m: 0.3}
  - id: 27
    name: whiteboard
    type: box
    size_m: [2, 0.03, 1.1]
    pose: {xyz: [2.6, -2.985, 1.55]}
    material: {color: [0.95, 0.95, 0.95], texture: {generator: speckle, cells: 30, color_a: [0.95, 0.95, 0.95], color_b: [0.1, 0.2, 0.6], contrast: 1.0}, texture_scale_m: 0.7}
  - id: 28
    name: door_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [-3.2, 3.075, 0], rpy_deg: [0, 0, 180]}
    material: {color: [0.35, 0.3, 0.25], texture: {generator: wood, seed: 10}, texture_scale_m: 1}
  - id: 29
    name: door
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [-3.2, 3, 1.025], rpy_deg: [0, 0, 180]}
    material: {color: [0.55, 0.38, 0.24], texture: {generator: door}, texture_fit: true}

  # ---- posters ----
  - id: 30
    name: poster_1
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [-2.3, 2.995, 1.6], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 31
    name: poster_2
    type: plane
    size_m: [0.8, 0.6]
    pose: {xyz: [1.5, 2.995, 1.6], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 32
    name: poster_3
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [3.4, 2.995, 1.6], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 33
    name: poster_4
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [-3.3, -2.995, 1.6], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 34
    name: poster_5
    type: plane
    size_m: [0.9, 0.6]
    pose: {xyz: [-0.3, -2.995, 1.6], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 35
    name: poster_6
    type: plane
    size_m: [0.6, 0.5]
    pose: {xyz: [3.995, -0.6, 2.2], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 36
    name: poster_7
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [3.995, 2.2, 1.6], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}

  # ---- a framed portrait from an image file that Debian installs (python-matplotlib-data) ----
  - id: 37
    name: portrait_frame
    type: box
    size_m: [0.62, 0.03, 0.74]
    pose: {xyz: [-0.55, 2.985, 1.55]}
    material: {color: [0.25, 0.18, 0.1], texture: {generator: wood, seed: 15, size_px: 256}, texture_scale_m: 0.5}
  - id: 38
    name: portrait
    type: plane
    size_m: [0.5, 0.62]
    pose: {xyz: [-0.55, 2.969, 1.55], rpy_deg: [90, 0, 0]}
    material: {texture: {file: /usr/share/matplotlib/mpl-data/sample_data/grace_hopper.jpg}, texture_fit: true}

  # ---- people: humanoid meshes walking looping paths (poses of the soles-centre, facing +x) ----
  - id: 101
    name: person_1
    type: humanoid
    height_m: 1.78
    stride_deg: 25
    dynamic: true
    path:
      - {t_s: 0, pose: {xyz: [-1.5, -1.2, 0], rpy_deg: [0, 0, 0]}}
      - {t_s: 4, pose: {xyz: [2.5, -1.2, 0], rpy_deg: [0, 0, 0]}}
      - {t_s: 4.6, pose: {xyz: [2.5, -1.2, 0], rpy_deg: [0, 0, 90]}}
      - {t_s: 7, pose: {xyz: [2.5, 1.2, 0], rpy_deg: [0, 0, 90]}}
      - {t_s: 7.6, pose: {xyz: [2.5, 1.2, 0], rpy_deg: [0, 0, 180]}}
      - {t_s: 11.6, pose: {xyz: [-1.5, 1.2, 0], rpy_deg: [0, 0, 180]}}
      - {t_s: 12.2, pose: {xyz: [-1.5, 1.2, 0], rpy_deg: [0, 0, 270]}}
      - {t_s: 14.6, pose: {xyz: [-1.5, -1.2, 0], rpy_deg: [0, 0, 270]}}
      - {t_s: 15.2, pose: {xyz: [-1.5, -1.2, 0], rpy_deg: [0, 0, 360]}}
    material: {color: [0.25, 0.3, 0.55], texture: {generator: noise, size_px: 256, cells: 16, contrast: 0.7}, texture_scale_m: 0.4}
  - id: 102
    name: person_2
    type: humanoid
    height_m: 1.65
    stride_deg: 20
    dynamic: true
    path:
      - {t_s: 0, pose: {xyz: [3, 0.3, 0], rpy_deg: [0, 0, 180]}}
      - {t_s: 6.25, pose: {xyz: [-2, 0.3, 0], rpy_deg: [0, 0, 180]}}
      - {t_s: 6.85, pose: {xyz: [-2, 0.3, 0], rpy_deg: [0, 0, 90]}}
      - {t_s: 7.45, pose: {xyz: [-2, 0.3, 0], rpy_deg: [0, 0, 0]}}
      - {t_s: 13.7, pose: {xyz: [3, 0.3, 0], rpy_deg: [0, 0, 0]}}
      - {t_s: 14.3, pose: {xyz: [3, 0.3, 0], rpy_deg: [0, 0, -90]}}
      - {t_s: 14.9, pose: {xyz: [3, 0.3, 0], rpy_deg: [0, 0, -180]}}
    material: {color: [0.6, 0.25, 0.2], texture: {generator: noise, size_px: 256, cells: 16, contrast: 0.7}, texture_scale_m: 0.4}
  - id: 103
    name: person_3
    type: humanoid
    height_m: 1.85
    stride_deg: 30
    dynamic: true
    path:
      - {t_s: 0, pose: {xyz: [-1, 1.6, 0], rpy_deg: [0, 0, -46.848]}}
      - {t_s: 3.655, pose: {xyz: [2, -1.6, 0], rpy_deg: [0, 0, -46.848]}}
      - {t_s: 4.255, pose: {xyz: [2, -1.6, 0], rpy_deg: [0, 0, -136.848]}}
      - {t_s: 4.855, pose: {xyz: [2, -1.6, 0], rpy_deg: [0, 0, -226.848]}}
      - {t_s: 8.511, pose: {xyz: [-1, 1.6, 0], rpy_deg: [0, 0, -226.848]}}
      - {t_s: 9.111, pose: {xyz: [-1, 1.6, 0], rpy_deg: [0, 0, -316.848]}}
      - {t_s: 9.711, pose: {xyz: [-1, 1.6, 0], rpy_deg: [0, 0, -406.848]}}
    material: {color: [0.2, 0.45, 0.25], texture: {generator: noise, size_px: 256, cells: 16, contrast: 0.7}, texture_scale_m: 0.4}
