# corridor_blank.yaml -- corridor.yaml (the DAUIN corridor of paper 001) with landmarks scarce, the
# scene of paper 003's claim that the motion model makes the robot far less dependent on a stream
# of re-detectable landmarks: floor, ceiling and walls carry no texture anywhere, and between
# x = 9 and 17 m of the A-B stretch every object is gone (the column, doors 3 and 4, the
# fire-hose cabinet, lamps, radiators and posters), so the camera sees plain planes there: no
# features, and ICP has nothing to hold along the corridor's axis. Elsewhere doors, posters and
# furniture stay, as in corridor.yaml. Made from corridor.yaml by removing those objects and the
# shell's textures; coordinates and the free floor are as there.

name: corridor_blank
light_dir: [0.3, 0.2, -1]
ambient: 0.35

objects:

  # ---- shell: floor, ceiling, walls (the left wall has the side-room opening at x = 20..24) ----
  - id: 1
    name: floor
    type: box
    size_m: [30.3, 2.5, 0.1]
    pose: {xyz: [15, 0, -0.05]}
    material: &floor {color: [0.7, 0.7, 0.68]}
  - id: 2
    name: ceiling
    type: box
    size_m: [30.3, 2.5, 0.1]
    pose: {xyz: [15, 0, 2.85]}
    material: &ceiling {color: [0.9, 0.9, 0.88]}
  - id: 3
    name: wall_start
    type: box
    size_m: [0.15, 2.2, 2.8]
    pose: {xyz: [-0.075, 0, 1.4]}
    material: &wall {color: [0.86, 0.85, 0.8]}
  - id: 4
    name: wall_end
    type: box
    size_m: [0.15, 2.2, 2.8]
    pose: {xyz: [30.075, 0, 1.4]}
    material: *wall
  - id: 5
    name: wall_right
    type: box
    size_m: [30, 0.15, 2.8]
    pose: {xyz: [15, -1.175, 1.4]}
    material: *wall
  - id: 6
    name: wall_left_a
    type: box
    size_m: [20, 0.15, 2.8]
    pose: {xyz: [10, 1.175, 1.4]}
    material: *wall
  - id: 7
    name: wall_left_b
    type: box
    size_m: [6, 0.15, 2.8]
    pose: {xyz: [27, 1.175, 1.4]}
    material: *wall
  - id: 8
    name: wall_left_lintel
    type: box
    size_m: [4, 0.15, 0.5]
    pose: {xyz: [22, 1.175, 2.55]}
    material: *wall


  # ---- doors in door frames (door faces +-y, handle on the viewer's right) ----
  - id: 10
    name: door_1_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [3.5, -1.175, 0]}
    material: &frame {color: [0.35, 0.3, 0.25], texture: {generator: wood, seed: 5}, texture_scale_m: 1}
  - id: 11
    name: door_1
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [3.5, -1.1, 1.025]}
    material: {color: [0.55, 0.38, 0.24], texture: {generator: door}, texture_fit: true}
  - id: 12
    name: door_2_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [8, 1.175, 0], rpy_deg: [0, 0, 180]}
    material: *frame
  - id: 13
    name: door_2
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [8, 1.1, 1.025], rpy_deg: [0, 0, 180]}
    material: {color: [0.45, 0.5, 0.6], texture: {generator: door}, texture_fit: true}
  - id: 18
    name: door_5_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [26.5, -1.175, 0]}
    material: *frame
  - id: 19
    name: door_5
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [26.5, -1.1, 1.025]}
    material: {color: [0.45, 0.5, 0.6], texture: {generator: door}, texture_fit: true}
  - id: 20
    name: door_6_frame
    type: door_frame
    size_m: [0.9, 0.19, 2.05]
    pose: {xyz: [28.3, 1.175, 0], rpy_deg: [0, 0, 180]}
    material: *frame
  - id: 21
    name: door_6
    type: box
    size_m: [0.9, 0.03, 2.05]
    pose: {xyz: [28.3, 1.1, 1.025], rpy_deg: [0, 0, 180]}
    material: {color: [0.55, 0.38, 0.24], texture: {generator: door}, texture_fit: true}

  # ---- fire safety: extinguisher and fire-hose cabinet on the left wall, seen on A-B ----
  - id: 22
    name: fire_extinguisher
    type: cylinder
    radius_m: 0.085
    height_m: 0.52
    segments: 24
    pose: {xyz: [5.5, 1.01, 0.86]}
    material: {color: [0.8, 0.08, 0.06]}
  - id: 23
    name: fire_extinguisher_head
    type: cylinder
    radius_m: 0.03
    height_m: 0.12
    segments: 12
    pose: {xyz: [5.5, 1.01, 1.18]}
    material: {color: [0.15, 0.15, 0.15]}
  - id: 24
    name: fire_extinguisher_sign
    type: plane
    size_m: [0.3, 0.3]
    pose: {xyz: [5.5, 1.096, 1.6], rpy_deg: [90, 0, 0]}
    material: {color: [0.85, 0.1, 0.08], texture: {generator: poster, size_px: 256, cells: 3}, texture_fit: true}

  # ---- notice boards, ceiling lamps, radiators ----
  - id: 26
    name: noticeboard_1
    type: box
    size_m: [1.5, 0.03, 1]
    pose: {xyz: [6.5, -1.085, 1.5]}
    material: {color: [0.6, 0.45, 0.3], texture: {generator: speckle, cells: 40, color_a: [0.62, 0.46, 0.3], contrast: 0.9}, texture_scale_m: 0.8}
  - id: 27
    name: noticeboard_2
    type: box
    size_m: [1.5, 0.03, 1]
    pose: {xyz: [18, 1.085, 1.5]}
    material: {color: [0.6, 0.45, 0.3], texture: {generator: speckle, cells: 40, color_a: [0.55, 0.42, 0.3], contrast: 0.9}, texture_scale_m: 0.8}
  - id: 28
    name: lamp_1
    type: box
    size_m: [1.2, 0.3, 0.06]
    pose: {xyz: [2, 0, 2.77]}
    material: &lamp {color: [0.97, 0.97, 0.95]}
  - id: 29
    name: lamp_2
    type: box
    size_m: [1.2, 0.3, 0.06]
    pose: {xyz: [6, 0, 2.77]}
    material: *lamp
  - id: 32
    name: lamp_5
    type: box
    size_m: [1.2, 0.3, 0.06]
    pose: {xyz: [18, 0, 2.77]}
    material: *lamp
  - id: 33
    name: lamp_6
    type: box
    size_m: [1.2, 0.3, 0.06]
    pose: {xyz: [22, 0, 2.77]}
    material: *lamp
  - id: 34
    name: lamp_7
    type: box
    size_m: [1.2, 0.3, 0.06]
    pose: {xyz: [26, 0, 2.77]}
    material: *lamp
  - id: 35
    name: radiator_1
    type: box
    size_m: [1, 0.08, 0.6]
    pose: {xyz: [1.8, -1.06, 0.45]}
    material: &radiator {color: [0.92, 0.92, 0.9], texture: {generator: tiles, seed: 6, size_px: 256, cells: 24, contrast: 0.2}, texture_scale_m: 1}
  - id: 37
    name: radiator_3
    type: box
    size_m: [1, 0.08, 0.6]
    pose: {xyz: [23, -1.06, 0.45]}
    material: *radiator
  - id: 39
    name: radiator_5
    type: box
    size_m: [1, 0.08, 0.6]
    pose: {xyz: [29.35, 1.06, 0.45]}
    material: *radiator

  # ---- posters on both walls (planes 5 mm proud of the wall; each gets its own seed = id) ----
  - id: 40
    name: poster_1
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [1.2, 1.095, 1.35], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 41
    name: poster_2
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [2.6, 1.095, 1.45], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 42
    name: poster_3
    type: plane
    size_m: [0.8, 0.6]
    pose: {xyz: [4.3, 1.095, 1.55], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 43
    name: poster_4
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [5, -1.095, 1.35], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 44
    name: poster_5
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [7, 1.095, 1.45], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 51
    name: poster_12
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [19.3, -1.095, 1.55], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 52
    name: poster_13
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [21, -1.095, 1.35], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 53
    name: poster_14
    type: plane
    size_m: [0.9, 0.6]
    pose: {xyz: [22.5, -1.095, 1.45], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 54
    name: poster_15
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [24.5, -1.095, 1.55], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 55
    name: poster_16
    type: plane
    size_m: [0.6, 0.85]
    pose: {xyz: [25.2, 1.095, 1.35], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 56
    name: poster_17
    type: plane
    size_m: [0.5, 0.7]
    pose: {xyz: [27.3, 1.095, 1.45], rpy_deg: [90, 0, 0]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 57
    name: poster_18
    type: plane
    size_m: [0.7, 0.5]
    pose: {xyz: [28.5, -1.095, 1.55], rpy_deg: [90, 0, 180]}
    material: {texture: {generator: poster, cells: 10}, texture_fit: true}
  - id: 58
    name: poster_end
    type: plane
    size_m: [1, 1.4]
    pose: {xyz: [29.995, 0.2, 1.5], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 14}, texture_fit: true}
  - id: 59
    name: poster_start
    type: plane
    size_m: [1, 1.4]
    pose: {xyz: [0.005, -0.2, 1.5], rpy_deg: [90, 0, 90]}
    material: {texture: {generator: poster, cells: 14}, texture_fit: true}

  # ---- side room, x = 18.5..25.5, y = 1.25..6.25, seen while turning on C-D ----
  - id: 60
    name: room_floor
    type: box
    size_m: [7.3, 5.15, 0.1]
    pose: {xyz: [22, 3.825, -0.05]}
    material: {color: [0.3, 0.32, 0.42], texture: {generator: carpet, seed: 7}, texture_scale_m: 1}
  - id: 61
    name: room_ceiling
    type: box
    size_m: [7.3, 5.15, 0.1]
    pose: {xyz: [22, 3.825, 2.85]}
    material: *ceiling
  - id: 62
    name: room_wall_back
    type: box
    size_m: [7.3, 0.15, 2.8]
    pose: {xyz: [22, 6.325, 1.4]}
    material: {texture: {generator: brick, seed: 8, cells: 16}, texture_scale_m: 2}
  - id: 63
    name: room_wall_west
    type: box
    size_m: [0.15, 5, 2.8]
    pose: {xyz: [18.425, 3.75, 1.4]}
    material: *wall
  - id: 64
    name: room_wall_east
    type: box
    size_m: [0.15, 5, 2.8]
    pose: {xyz: [25.575, 3.75, 1.4]}
    material: *wall
  - id: 65
    name: room_desk_1
    type: desk
    size_m: [1.6, 0.8, 0.75]
    pose: {xyz: [20.5, 5.75, 0]}
    material: &wood {color: [0.72, 0.52, 0.32], texture: {generator: wood, seed: 9}, texture_scale_m: 1}
  - id: 66
    name: room_desk_2
    type: desk
    size_m: [1.6, 0.8, 0.75]
    pose: {xyz: [23.5, 5.75, 0]}
    material: *wood
  - id: 67
    name: room_chair_1
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [20.5, 5, 0], rpy_deg: [0, 0, 90]}
    material: &chair {color: [0.2, 0.25, 0.45], texture: {generator: carpet, seed: 10, size_px: 256, cells: 16}, texture_scale_m: 0.5}
  - id: 68
    name: room_chair_2
    type: chair
    size_m: [0.45, 0.45, 0.9]
    pose: {xyz: [23.5, 5, 0], rpy_deg: [0, 0, 90]}
    material: *chair
  - id: 69
    name: room_shelf
    type: shelf
    size_m: [0.4, 1.2, 1.9]
    shelves: 4
    pose: {xyz: [18.7, 4, 0]}
    material: *wood
  - id: 70
    name: room_books_1
    type: box
    size_m: [0.25, 0.9, 0.28]
    pose: {xyz: [18.72, 4, 0.18]}
    material: {color: [0.2, 0.3, 0.6], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 71
    name: room_books_2
    type: box
    size_m: [0.25, 0.8, 0.28]
    pose: {xyz: [18.72, 4.05, 0.55]}
    material: {color: [0.7, 0.2, 0.15], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 72
    name: room_books_3
    type: box
    size_m: [0.25, 0.7, 0.28]
    pose: {xyz: [18.72, 4.1, 0.92]}
    material: {color: [0.2, 0.5, 0.3], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 73
    name: room_books_4
    type: box
    size_m: [0.25, 0.6, 0.28]
    pose: {xyz: [18.72, 4.15, 1.29]}
    material: {color: [0.8, 0.7, 0.2], texture: {generator: noise, size_px: 128, cells: 32, contrast: 0.9}, texture_scale_m: 0.3}
  - id: 74
    name: room_cabinet
    type: box
    size_m: [0.5, 1, 1.1]
    pose: {xyz: [25.25, 3.5, 0.55]}
    material: {color: [0.6, 0.62, 0.65], texture: {generator: door, cells: 2, color_a: [0.6, 0.62, 0.65], color_b: [0.3, 0.3, 0.32]}, texture_fit: true}
  - id: 75
    name: room_whiteboard
    type: box
    size_m: [2, 0.03, 1.2]
    pose: {xyz: [22, 6.235, 1.6]}
    material: {color: [0.95, 0.95, 0.95], texture: {generator: speckle, cells: 30, color_a: [0.95, 0.95, 0.95], color_b: [0.1, 0.2, 0.6], contrast: 1.0}, texture_scale_m: 0.7}
  - id: 76
    name: room_pot
    type: cylinder
    radius_m: 0.2
    height_m: 0.4
    segments: 24
    pose: {xyz: [25.15, 5.9, 0.2]}
    material: {color: [0.65, 0.35, 0.2], texture: {generator: noise, seed: 11, size_px: 128, cells: 8, contrast: 0.5}, texture_scale_m: 0.5}
  - id: 77
    name: room_plant
    type: plant
    height_m: 1.3
    pose: {xyz: [25.15, 5.9, 0.3]}
    material: {color: [0.2, 0.5, 0.15], texture: {generator: noise, seed: 13, size_px: 256, cells: 24, color_a: [0.25, 0.55, 0.18], color_b: [0.08, 0.25, 0.06], contrast: 0.9}, texture_scale_m: 0.3}
  - id: 78
    name: room_poster_1
    type: plane
    size_m: [0.7, 1]
    pose: {xyz: [18.505, 2.3, 1.5], rpy_deg: [90, 0, 90]}
    material: {texture: {generator: poster, cells: 12}, texture_fit: true}
  - id: 79
    name: room_poster_2
    type: plane
    size_m: [0.7, 1]
    pose: {xyz: [25.495, 5, 1.5], rpy_deg: [90, 0, -90]}
    material: {texture: {generator: poster, cells: 12}, texture_fit: true}
