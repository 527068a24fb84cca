# The room around the visuo-haptic desk (dissertation Fig. 3.6 and 6.7): a wooden desk
# top under the tag board, the back wall with three pictures, a red box on the right and
# a shelf of books on the left, every surface textured from the scenario's seed. Board
# frame (x right, y away from the participant, z up), metres; box and shelf positions
# are the centre of their bottom face. Keys: sim_devices/scene_background.hpp.
desk: {size: [1.6, 1.04], center: [0.0, -0.02], color_rgb: [152, 112, 74], grain: 1.0}
floor_color_rgb: [58, 58, 62]
wall: {y: 0.50, width: 1.6, height: 0.8, color_rgb: [206, 200, 188], pictures: 3}
boxes:
  - {position: [0.36, 0.30, 0.0], rpy_deg: [0, 0, -18], size: [0.18, 0.13, 0.12], color_rgb: [185, 40, 35]}
shelf: {position: [-0.36, 0.42, 0.0], width: 0.44, depth: 0.14, height: 0.34, books: 11, color_rgb: [120, 84, 50]}
