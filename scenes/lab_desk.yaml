# lab_desk.yaml -- the 3.3 m x 6.1 m laboratory of paper 000 (bionic depth filter), experiments I
# and II: a Kinect on a 90 cm high desk turns in yaw (a few degrees in exp. I, a 90 deg sweep in
# exp. II) and looks down the lab at desks, chairs, shelves, a cabinet, posters, a whiteboard, a
# door and a pot plant in the far left corner.
#
# Coordinates: world frame, metres, z up, floor at z = 0. The lab runs along +x from x = 0 (the
# wall behind the Kinect) to x = 6.1, between walls at y = -1.65 and y = +1.65 (left = +y);
# ceiling at z = 2.8.
#
# Camera: the Kinect desk ('kinect_desk', top at z = 0.9) stands at x = 0.2..1.0, y = -0.8..0.8; put
# the camera at about (0.75, 0, 0.95) looking +x and turn it in yaw about z (+-45 deg keeps the
# far half of the room, 1.2..5 m away, in view). Free floor: the aisle x = 1.3..5.3, |y| < 0.25,
# between the chairs.

name: lab_desk
light_dir: [0.3, 0.2, -1]
ambient: 0.35

objects:

  # ---- shell ----
  - id: 1
    name: floor
    type: box
    size_m: [6.4, 3.6, 0.1]
    pose: {xyz: [3.05, 0, -0.05]}
    material: {color: [0.72, 0.7, 0.66], texture: {generator: tiles, seed: 2, cells: 5}, texture_scale_m: 2}
  - id: 2
    name: ceiling
    type: box
    size_m: [6.4, 3.6, 0.1]
    pose: {xyz: [3.05, 0, 2.85]}
    material: {color: [0.9, 0.9, 0.88], texture: {generator: noise, seed: 3, contrast: 0.1}, texture_scale_m: 2}
  - id: 3
    name: wall_back
    type: box
    size_m: [0.15, 3.3, 2.8]
    pose: {xyz: [-0.075, 0, 1.4]}
    material: &wall {color: [0.86, 0.85, 0.8], texture: {generator: speckle, seed: 1, cells: 12}, texture_scale_m: 1.5}
  - id: 4
    name: wall_far
    type: box
    size_m: [0.15, 3.3, 2.8]
    pose: {xyz: [6.175, 0, 1.4]}
    material: {texture: {generator: brick, seed: 4, cells: 16}, texture_scale_m: 2}
  - id: 5
    name: wall_left
    type: box
    size_m: [6.4, 0.15, 2.8]
    pose: {xyz: [3.05, 1.725, 1.4]}
    material: *wall
  - id: 6
    name: wall_right
    type: box
    size_m: [6.4, 0.15, 2.8]
    pose: {xyz: [3.05, -1.725, 1.4]}
    material: *wall

  # ---- the 90 cm desk that carries the Kinect ----
  - id: 7
    name: kinect_desk
    type: desk
    size_m: [0.8, 1.6, 0.9]
    pose: {xyz: [0.6, 0, 0]}
    material: &wood {color: [0.72, 0.52, 0.32], texture: {generator: wood, seed: 5}, texture_scale_m: 1}

  # ---- desks along the side walls, with monitors and computers ----
  - id: 8
    name: desk_1
    type: desk
    size_m: [1.4, 0.8, 0.75]
    pose: {xyz: [2.6, 1.25, 0]}
    material: *wood
  - id: 9
    name: monitor_1
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [2.6, 1.45, 0.98]}
    material: &plastic {color: [0.12, 0.12, 0.14], texture: {generator: noise, seed: 6, size_px: 128, cells: 16, contrast: 0.5}, texture_scale_m: 0.3}
  - id: 10
    name: monitor_stand_1
    type: box
    size_m: [0.2, 0.15, 0.05]
    pose: {xyz: [2.6, 1.47, 0.775]}
    material: *plastic
  - id: 11
    name: computer_1
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [3.05, 1.3, 0.225]}
    material: {color: [0.75, 0.75, 0.78], texture: {generator: noise, seed: 8, size_px: 128, cells: 12, contrast: 0.4}, texture_scale_m: 0.5}
  - id: 12
    name: keyboard_1
    type: box
    size_m: [0.45, 0.15, 0.03]
    pose: {xyz: [2.6, 1.15, 0.765]}
    material: *plastic
  - id: 13
    name: desk_2
    type: desk
    size_m: [1.4, 0.8, 0.75]
    pose: {xyz: [4.3, 1.25, 0]}
    material: *wood
  - id: 14
    name: monitor_2
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [4.3, 1.45, 0.98]}
    material: *plastic
  - id: 15
    name: monitor_stand_2
    type: box
    size_m: [0.2, 0.15, 0.05]
    pose: {xyz: [4.3, 1.47, 0.775]}
    material: *plastic
  - id: 16
    name: computer_2
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [4.75, 1.3, 0.225]}
    material: {color: [0.75, 0.75, 0.78], texture: {generator: noise, seed: 8, size_px: 128, cells: 12, contrast: 0.4}, texture_scale_m: 0.5}
  - id: 17
    name: keyboard_2
    type: box
    size_m: [0.45, 0.15, 0.03]
    pose: {xyz: [4.3, 1.15, 0.765]}
    material: *plastic
  - id: 18
    name: desk_3
    type: desk
    size_m: [1.4, 0.8, 0.75]
    pose: {xyz: [3.2, -1.25, 0]}
    material: *wood
  - id: 19
    name: monitor_3
    type: box
    size_m: [0.55, 0.05, 0.36]
    pose: {xyz: [3.2, -1.45, 0.98]}
    material: *plastic
  - id: 20
    name: monitor_stand_3
    type: box
    size_m: [0.2, 0.15, 0.05]
    pose: {xyz: [3.2, -1.47, 0.775]}
    material: *plastic
  - id: 21
    name: computer_3
    type: box
    size_m: [0.2, 0.45, 0.45]
    pose: {xyz: [3.65, -1.3, 0.225]}
    material: {color: [0.75, 0.75, 0.78], texture: {generator: noise, seed: 8, size_px: 128, cells: 12, contrast: 0.4}, texture_scale_m: 0.5}
  - id: 22
    name: keyboard_3
    type: box
    size_m: [0.45, 0.15, 0.03]
    pose: {xyz: [3.2, -1.15, 0.765]}
    material: *plastic
  - id: 23
    name: chair_1
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [2.6, 0.5, 0], rpy_deg: [0, 0, 90]}
    material: &chair {color: [0.2, 0.25, 0.45], texture: {generator: carpet, seed: 7, size_px: 256, cells: 16}, texture_scale_m: 0.5}
  - id: 24
    name: chair_2
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [4.2, 0.55, 0], rpy_deg: [0, 0, 75]}
    material: *chair
  - id: 25
    name: chair_3
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [3.3, -0.5, 0], rpy_deg: [0, 0, -90]}
    material: *chair

  # ---- storage: a shelf and a cabinet at the far wall, books ----
  - id: 26
    name: shelf
    type: shelf
    size_m: [0.4, 1.2, 1.9]
    shelves: 4
    pose: {xyz: [5.9, -0.6, 0], rpy_deg: [0, 0, 180]}
    material: *wood
  - id: 27
    name: books_1
    type: box
    size_m: [0.25, 0.9, 0.28]
    pose: {xyz: [5.88, -0.6, 0.18]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 28
    name: books_2
    type: box
    size_m: [0.25, 0.75, 0.28]
    pose: {xyz: [5.88, -0.55, 0.55]}
    material: {color: [0.7, 0.2, 0.15], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 29
    name: books_3
    type: box
    size_m: [0.25, 0.6, 0.28]
    pose: {xyz: [5.88, -0.5, 0.92]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 30
    name: books_4
    type: box
    size_m: [0.25, 0.45, 0.28]
    pose: {xyz: [5.88, -0.45, 1.29]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 31
    name: shelf_low
    type: shelf
    size_m: [0.35, 0.6, 1.2]
    shelves: 2
    pose: {xyz: [5.3, 1.475, 0], rpy_deg: [0, 0, -90]}
    material: *wood
  - id: 32
    name: files_1
    type: box
    size_m: [0.45, 0.25, 0.3]
    pose: {xyz: [5.3, 1.46, 0.19]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 33
    name: files_2
    type: box
    size_m: [0.35, 0.25, 0.3]
    pose: {xyz: [5.27, 1.46, 0.58]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 34
    name: files_3
    type: box
    size_m: [0.25, 0.25, 0.3]
    pose: {xyz: [5.24, 1.46, 0.97]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 35
    name: cabinet
    type: box
    size_m: [0.5, 0.9, 1.2]
    pose: {xyz: [5.85, 0.55, 0.6]}
    material: {color: [0.6, 0.62, 0.65], texture: {generator: door, cells: 2, color_a: [0.6, 0.62, 0.65], color_b: [0.3, 0.3, 0.32]}, texture_fit: true}
  - id: 36
    name: box_on_cabinet
    type: box
    size_m: [0.4, 0.5, 0.3]
    pose: {xyz: [5.85, 0.5, 1.35]}
    material: {color: [0.7, 0.55, 0.35], texture: {generator: speckle, seed: 14, size_px: 256, cells: 20, color_a: [0.7, 0.55, 0.35], contrast: 0.8}, texture_scale_m: 0.5}

  # ---- the pot plant in the far left corner ----
  - id: 37
    name: plant_pot
    type: cylinder
    radius_m: 0.2
    height_m: 0.4
    segments: 24
    pose: {xyz: [5.8, 1.35, 0.2]}
    material: {color: [0.65, 0.35, 0.2], texture: {generator: noise, seed: 11, size_px: 128, cells: 8, contrast: 0.5}, texture_scale_m: 0.5}
  - id: 38
    name: plant
    type: plant
    height_m: 1.4
    pose: {xyz: [5.8, 1.35, 0.3]}
    material: {color: [0.2, 0.5, 0.15], texture: {generator: noise, seed: 13, size_px: 256, cells: 24, color_a: [0.25, 0.55, 0.18], color_b: [0.08, 0.25, 0.06], contrast: 0.9}, texture_scale_m: 0.3}

  # ---- wall fittings: door, whiteboard, posters, a waste bin ----
  - id: 39
    name: door_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [1.6, -1.725, 0]}
    material: {color: [0.35, 0.3, 0.25], texture: {generator: wood, seed: 8}, texture_scale_m: 1}
  - id: 40
    name: door
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [1.6, -1.65, 1.025]}
    material: {color: [0.55, 0.38, 0.24], texture: {generator: door}, texture_fit: true}
  - id: 41
    name: whiteboard
    type: box
    size_m: [1.8, 0.03, 1.1]
    pose: {xyz: [4.6, -1.635, 1.55]}
    material: {color: [0.95, 0.95, 0.95], texture: {generator: speckle, cells: 30, color_a: [0.95, 0.95, 0.95], color_b: [0.1, 0.2, 0.6], contrast: 1.0}, texture_scale_m: 0.7}
  - id: 42
    name: poster_1
    type: plane
    size_m: [0.6, 0.8]
    pose: {xyz: [6.095, 1, 1.6], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 43
    name: poster_2
    type: plane
    size_m: [0.9, 0.45]
    pose: {xyz: [6.095, -0.6, 2.25], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 44
    name: poster_3
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [1.6, 1.645, 1.5], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 45
    name: poster_4
    type: plane
    size_m: [0.8, 0.6]
    pose: {xyz: [3.4, 1.645, 1.65], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 46
    name: poster_5
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [5.3, 1.645, 1.5], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 47
    name: poster_6
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [2.6, -1.645, 1.6], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 48
    name: poster_7
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [0.005, 0.9, 1.6], rpy_deg: [90, 0, 90]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 49
    name: waste_bin
    type: cylinder
    radius_m: 0.15
    height_m: 0.35
    segments: 20
    pose: {xyz: [5, -1.35, 0.175]}
    material: {color: [0.3, 0.35, 0.3], texture: {generator: noise, seed: 12, size_px: 128, cells: 8}, texture_scale_m: 0.3}
