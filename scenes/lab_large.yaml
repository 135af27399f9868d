# lab_large.yaml -- the 10.5 m x 6 m laboratory of paper 000 (bionic depth filter), experiment
# III: a three-omni-wheel robot with its Kinect 33 cm above the floor circles the lab at about
# 0.2 m/s around a central island of six desks with chairs, past shelves, cabinets, wall desks,
# radiators, posters, a whiteboard, a door and pot plants. Low furniture (chairs, computers, bins,
# radiators, boxes, skirting) gives the low camera something to see.
#
# Coordinates: world frame, metres, z up, floor at z = 0. The room is centred on the origin:
# x = -5.25..5.25 (along the room), y = -3..3 (left = +y); ceiling at z = 3.0.
#
# Free floor: a ring around the island. The island with its chairs occupies |x| < 2.4, |y| < 1.35;
# wall furniture stays in |x| > 4.7 or |y| > 2.4. A loop that circles the lab with 0.3 m to spare
# for a 0.5 m wide robot: the rectangle with corners (+-3.8, +-1.9), e.g. counter-clockwise from
# (-3.8, -1.9) heading +x.

name: lab_large
light_dir: [0.3, 0.2, -1]
ambient: 0.35

objects:

  # ---- shell ----
  - id: 1
    name: floor
    type: box
    size_m: [10.8, 6.3, 0.1]
    pose: {xyz: [0, 0, -0.05]}
    material: {color: [0.72, 0.7, 0.66], texture: {generator: tiles, seed: 2, cells: 4, contrast: 0.8}, texture_scale_m: 2}
  - id: 2
    name: ceiling
    type: box
    size_m: [10.8, 6.3, 0.1]
    pose: {xyz: [0, 0, 3.05]}
    material: {color: [0.9, 0.9, 0.88], texture: {generator: noise, seed: 3, contrast: 0.1}, texture_scale_m: 2}
  - id: 3
    name: wall_px
    type: box
    size_m: [0.15, 6, 3]
    pose: {xyz: [5.325, 0, 1.5]}
    material: &wall {color: [0.86, 0.85, 0.8], texture: {generator: speckle, seed: 1, cells: 12}, texture_scale_m: 1.5}
  - id: 4
    name: wall_nx
    type: box
    size_m: [0.15, 6, 3]
    pose: {xyz: [-5.325, 0, 1.5]}
    material: {texture: {generator: brick, seed: 4, cells: 16}, texture_scale_m: 2}
  - id: 5
    name: wall_py
    type: box
    size_m: [10.8, 0.15, 3]
    pose: {xyz: [0, 3.075, 1.5]}
    material: *wall
  - id: 6
    name: wall_ny
    type: box
    size_m: [10.8, 0.15, 3]
    pose: {xyz: [0, -3.075, 1.5]}
    material: *wall
  - id: 7
    name: skirting_py
    type: box
    size_m: [10.5, 0.02, 0.1]
    pose: {xyz: [0, 2.99, 0.05]}
    material: &skirting {color: [0.4, 0.3, 0.22], texture: {generator: wood, seed: 5, cells: 2}, texture_scale_m: 1}
  - id: 8
    name: skirting_ny
    type: box
    size_m: [10.5, 0.02, 0.1]
    pose: {xyz: [0, -2.99, 0.05]}
    material: *skirting
  - id: 9
    name: skirting_px
    type: box
    size_m: [0.02, 5.96, 0.1]
    pose: {xyz: [5.24, 0, 0.05]}
    material: *skirting

  # ---- the central island: six desks, monitors, computers, chairs around it ----
  - id: 10
    name: island_desk_1
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [-1.6, 0.4, 0]}
    material: &wood {color: [0.72, 0.52, 0.32], texture: {generator: wood, seed: 6}, texture_scale_m: 1}
  - id: 11
    name: island_monitor_1
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [-1.6, 0.15, 0.98]}
    material: &plastic {color: [0.12, 0.12, 0.14], texture: {generator: noise, seed: 7, size_px: 128, cells: 16, contrast: 0.5}, texture_scale_m: 0.3}
  - id: 12
    name: island_computer_1
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [-1.15, 0.4, 0.225]}
    material: &grey {color: [0.75, 0.75, 0.78], texture: {generator: noise, seed: 8, size_px: 128, cells: 12, contrast: 0.4}, texture_scale_m: 0.5}
  - id: 13
    name: island_chair_1
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [-1.7, 1.05, 0], rpy_deg: [0, 0, -90]}
    material: &chair {color: [0.2, 0.25, 0.45], texture: {generator: carpet, seed: 9, size_px: 256, cells: 16}, texture_scale_m: 0.5}
  - id: 14
    name: island_desk_2
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [-1.6, -0.4, 0]}
    material: *wood
  - id: 15
    name: island_monitor_2
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [-1.6, -0.15, 0.98]}
    material: *plastic
  - id: 16
    name: island_computer_2
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [-1.15, -0.4, 0.225]}
    material: *grey
  - id: 17
    name: island_chair_2
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [-1.5, -1.05, 0], rpy_deg: [0, 0, 100]}
    material: *chair
  - id: 18
    name: island_desk_3
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [0, 0.4, 0]}
    material: *wood
  - id: 19
    name: island_monitor_3
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [0, 0.15, 0.98]}
    material: *plastic
  - id: 20
    name: island_computer_3
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [0.45, 0.4, 0.225]}
    material: *grey
  - id: 21
    name: island_chair_3
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [-0.1, 1.05, 0], rpy_deg: [0, 0, -100]}
    material: *chair
  - id: 22
    name: island_desk_4
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [0, -0.4, 0]}
    material: *wood
  - id: 23
    name: island_monitor_4
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [0, -0.15, 0.98]}
    material: *plastic
  - id: 24
    name: island_computer_4
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [0.45, -0.4, 0.225]}
    material: *grey
  - id: 25
    name: island_chair_4
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [0.1, -1.05, 0], rpy_deg: [0, 0, 90]}
    material: *chair
  - id: 26
    name: island_desk_5
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [1.6, 0.4, 0]}
    material: *wood
  - id: 27
    name: island_monitor_5
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [1.6, 0.15, 0.98]}
    material: *plastic
  - id: 28
    name: island_computer_5
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [2.05, 0.4, 0.225]}
    material: *grey
  - id: 29
    name: island_chair_5
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [1.5, 1.05, 0], rpy_deg: [0, 0, -80]}
    material: *chair
  - id: 30
    name: island_desk_6
    type: desk
    size_m: [1.5, 0.8, 0.75]
    pose: {xyz: [1.6, -0.4, 0]}
    material: *wood
  - id: 31
    name: island_monitor_6
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [1.6, -0.15, 0.98]}
    material: *plastic
  - id: 32
    name: island_computer_6
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [2.05, -0.4, 0.225]}
    material: *grey
  - id: 33
    name: island_chair_6
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [1.7, -1.05, 0], rpy_deg: [0, 0, 80]}
    material: *chair

  # ---- along the +y wall: shelves with books, a cabinet, a radiator, a plant ----
  - id: 34
    name: shelf_1
    type: shelf
    size_m: [0.4, 1.2, 1.9]
    shelves: 4
    pose: {xyz: [-3.6, 2.8, 0], rpy_deg: [0, 0, -90]}
    material: *wood
  - id: 35
    name: books_1_1
    type: box
    size_m: [0.9, 0.25, 0.28]
    pose: {xyz: [-3.6, 2.78, 0.18]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 36
    name: books_1_2
    type: box
    size_m: [0.75, 0.25, 0.28]
    pose: {xyz: [-3.6, 2.78, 0.55]}
    material: {color: [0.7, 0.2, 0.15], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 37
    name: books_1_3
    type: box
    size_m: [0.6, 0.25, 0.28]
    pose: {xyz: [-3.6, 2.78, 0.92]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 38
    name: books_1_4
    type: box
    size_m: [0.45, 0.25, 0.28]
    pose: {xyz: [-3.6, 2.78, 1.29]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 39
    name: shelf_2
    type: shelf
    size_m: [0.4, 1.2, 1.9]
    shelves: 4
    pose: {xyz: [-2.2, 2.8, 0], rpy_deg: [0, 0, -90]}
    material: *wood
  - id: 40
    name: books_2_1
    type: box
    size_m: [0.75, 0.25, 0.28]
    pose: {xyz: [-2.2, 2.78, 0.18]}
    material: {color: [0.7, 0.2, 0.15], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 41
    name: books_2_2
    type: box
    size_m: [0.6, 0.25, 0.28]
    pose: {xyz: [-2.2, 2.78, 0.55]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 42
    name: books_2_3
    type: box
    size_m: [0.45, 0.25, 0.28]
    pose: {xyz: [-2.2, 2.78, 0.92]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 43
    name: books_2_4
    type: box
    size_m: [0.9, 0.25, 0.28]
    pose: {xyz: [-2.2, 2.78, 1.29]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 44
    name: cabinet_1
    type: box
    size_m: [0.9, 0.5, 1.2]
    pose: {xyz: [-0.4, 2.75, 0.6]}
    material: &cabinet {color: [0.6, 0.62, 0.65], texture: {generator: door, cells: 2, color_a: [0.6, 0.62, 0.65], color_b: [0.3, 0.3, 0.32]}, texture_fit: true}
  - id: 45
    name: cabinet_2
    type: box
    size_m: [0.9, 0.5, 0.8]
    pose: {xyz: [0.6, 2.75, 0.4]}
    material: *cabinet
  - id: 46
    name: radiator_1
    type: box
    size_m: [1.2, 0.08, 0.6]
    pose: {xyz: [2.2, 2.96, 0.45]}
    material: &radiator {color: [0.92, 0.92, 0.9], texture: {generator: tiles, seed: 10, size_px: 256, cells: 24, contrast: 0.2}, texture_scale_m: 1}
  - id: 47
    name: radiator_2
    type: box
    size_m: [1.2, 0.08, 0.6]
    pose: {xyz: [-1, -2.96, 0.45]}
    material: *radiator
  - id: 48
    name: plant_pot_1
    type: cylinder
    radius_m: 0.2
    height_m: 0.4
    pose: {xyz: [4.95, 2.7, 0.2]}
    material: &pot {color: [0.65, 0.35, 0.2], texture: {generator: noise, seed: 11, size_px: 128, cells: 8, contrast: 0.5}, texture_scale_m: 0.5}
  - id: 49
    name: plant_1
    type: plant
    height_m: 1.4
    pose: {xyz: [4.95, 2.7, 0.3]}
    material: &leaves {color: [0.2, 0.5, 0.15], texture: {generator: noise, seed: 13, size_px: 256, cells: 24, color_a: [0.25, 0.55, 0.18], color_b: [0.08, 0.25, 0.06], contrast: 0.9}, texture_scale_m: 0.3}
  - id: 50
    name: plant_pot_2
    type: cylinder
    radius_m: 0.2
    height_m: 0.4
    pose: {xyz: [-4.95, -2.7, 0.2]}
    material: *pot
  - id: 51
    name: plant_2
    type: plant
    height_m: 1.1
    pose: {xyz: [-4.95, -2.7, 0.3]}
    material: *leaves

  # ---- along the -y wall: desks against the wall with computers, a bin, boxes ----
  - id: 52
    name: wall_desk_1
    type: desk
    size_m: [1.5, 0.6, 0.75]
    pose: {xyz: [-3.4, -2.7, 0]}
    material: *wood
  - id: 53
    name: wall_monitor_1
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [-3.4, -2.85, 0.98]}
    material: *plastic
  - id: 54
    name: wall_computer_1
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [-3.85, -2.7, 0.225]}
    material: *grey
  - id: 55
    name: wall_desk_2
    type: desk
    size_m: [1.5, 0.6, 0.75]
    pose: {xyz: [0.9, -2.7, 0]}
    material: *wood
  - id: 56
    name: wall_monitor_2
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [0.9, -2.85, 0.98]}
    material: *plastic
  - id: 57
    name: wall_computer_2
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [0.45, -2.7, 0.225]}
    material: *grey
  - id: 58
    name: wall_desk_3
    type: desk
    size_m: [1.5, 0.6, 0.75]
    pose: {xyz: [2.6, -2.7, 0]}
    material: *wood
  - id: 59
    name: wall_monitor_3
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [2.6, -2.85, 0.98]}
    material: *plastic
  - id: 60
    name: wall_computer_3
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [2.15, -2.7, 0.225]}
    material: *grey
  - id: 61
    name: waste_bin
    type: cylinder
    radius_m: 0.15
    height_m: 0.35
    segments: 20
    pose: {xyz: [-2.2, -2.75, 0.175]}
    material: {color: [0.3, 0.35, 0.3], texture: {generator: noise, seed: 12, size_px: 128, cells: 8}, texture_scale_m: 0.3}
  - id: 62
    name: box_1
    type: box
    size_m: [0.5, 0.4, 0.35]
    pose: {xyz: [4.2, -2.75, 0.175]}
    material: &cardboard {color: [0.7, 0.55, 0.35], texture: {generator: speckle, seed: 14, size_px: 256, cells: 20, color_a: [0.7, 0.55, 0.35], contrast: 0.8}, texture_scale_m: 0.5}
  - id: 63
    name: box_2
    type: box
    size_m: [0.4, 0.35, 0.3]
    pose: {xyz: [4.2, -2.75, 0.5], rpy_deg: [0, 0, 15]}
    material: *cardboard

  # ---- the +x end: whiteboard and cabinets; the -x end: brick wall, door, boxes ----
  - id: 64
    name: whiteboard
    type: box
    size_m: [0.03, 2, 1.2]
    pose: {xyz: [5.235, 0.3, 1.6]}
    material: {color: [0.95, 0.95, 0.95], texture: {generator: speckle, cells: 30, color_a: [0.95, 0.95, 0.95], color_b: [0.1, 0.2, 0.6], contrast: 1.0}, texture_scale_m: 0.7}
  - id: 65
    name: cabinet_3
    type: box
    size_m: [0.5, 0.9, 0.9]
    pose: {xyz: [5, -1.8, 0.45]}
    material: *cabinet
  - id: 66
    name: cabinet_4
    type: box
    size_m: [0.5, 0.9, 0.9]
    pose: {xyz: [5, 1.7, 0.45]}
    material: *cabinet
  - id: 67
    name: door_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [-5.325, 1.2, 0], rpy_deg: [0, 0, 90]}
    material: {color: [0.35, 0.3, 0.25], texture: {generator: wood, seed: 11}, texture_scale_m: 1}
  - id: 68
    name: door
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [-5.25, 1.2, 1.025], rpy_deg: [0, 0, -90]}
    material: {color: [0.55, 0.38, 0.24], texture: {generator: door}, texture_fit: true}
  - id: 69
    name: box_3
    type: box
    size_m: [0.4, 0.5, 0.45]
    pose: {xyz: [-5, -1.2, 0.225]}
    material: *cardboard

  # ---- posters (planes 5 mm proud of the walls) ----
  - id: 70
    name: poster_1
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [-4.75, 2.995, 1.55], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 71
    name: poster_2
    type: plane
    size_m: [0.8, 0.6]
    pose: {xyz: [-1, 2.995, 1.65], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 72
    name: poster_3
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [1.5, 2.995, 1.55], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 73
    name: poster_4
    type: plane
    size_m: [0.7, 0.5]
    pose: {xyz: [3.6, 2.995, 1.65], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 74
    name: poster_5
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [-4.5, -2.995, 1.55], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 75
    name: poster_6
    type: plane
    size_m: [0.9, 0.6]
    pose: {xyz: [-1, -2.995, 1.65], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 76
    name: poster_7
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [1.8, -2.995, 1.55], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 77
    name: poster_8
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [3.8, -2.995, 1.65], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 78
    name: poster_nx_1
    type: plane
    size_m: [0.7, 1]
    pose: {xyz: [-5.245, -0.4, 1.6], rpy_deg: [90, 0, 90]}
    material: {texture: {generator: poster, cells: 12}, texture_fit: true}
  - id: 79
    name: poster_nx_2
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [-5.245, -2.2, 1.6], rpy_deg: [90, 0, 90]}
    material: {texture: {generator: poster, cells: 12}, texture_fit: true}
