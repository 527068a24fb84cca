# Tags on the desk around the prototype, in the board (desk) frame: x right,
# y away from the participant, z up. A tag's frame: x right, y up as its bitmap
# is seen, z out of the tag; size = edge of the black square, metres.
family: tag36h11
tags:
  - {id: 0, size: 0.05, position: [-0.24, -0.06, 0.0], rpy_deg: [0, 0, 0]}
  - {id: 1, size: 0.05, position: [ 0.24, -0.06, 0.0], rpy_deg: [0, 0, 0]}
  - {id: 2, size: 0.05, position: [-0.24,  0.18, 0.0], rpy_deg: [0, 0, 0]}
  - {id: 3, size: 0.05, position: [ 0.24,  0.18, 0.0], rpy_deg: [0, 0, 0]}
