name: two_boxes
objects:
  - {id: 1, name: floor, type: box, size_m: [4, 4, 0.1], pose: {xyz: [0, 0, -0.05]}}
  - id: 2
    name: crate
    type: box
    size_m: [1, 2, 3]
    pose: {xyz: [1, 0, 1.5], rpy_deg: [0, 0, 90]}
    material: {color: [0.2, 0.4, 0.6], texture: {generator: checkerboard, size_px: 32, cells: 4}}
