# A planar 4 x 3 grid of tag36h11 tags for camera calibration (imp calibrate
# camera|stereo --board): 40 mm tags, 55 mm apart, ids 20-31.
family: tag36h11
tags:
  - {id: 20, size: 0.04, position: [-0.0825, 0.0550, 0.0]}
  - {id: 21, size: 0.04, position: [-0.0275, 0.0550, 0.0]}
  - {id: 22, size: 0.04, position: [0.0275, 0.0550, 0.0]}
  - {id: 23, size: 0.04, position: [0.0825, 0.0550, 0.0]}
  - {id: 24, size: 0.04, position: [-0.0825, 0.0000, 0.0]}
  - {id: 25, size: 0.04, position: [-0.0275, 0.0000, 0.0]}
  - {id: 26, size: 0.04, position: [0.0275, 0.0000, 0.0]}
  - {id: 27, size: 0.04, position: [0.0825, 0.0000, 0.0]}
  - {id: 28, size: 0.04, position: [-0.0825, -0.0550, 0.0]}
  - {id: 29, size: 0.04, position: [-0.0275, -0.0550, 0.0]}
  - {id: 30, size: 0.04, position: [0.0275, -0.0550, 0.0]}
  - {id: 31, size: 0.04, position: [0.0825, -0.0550, 0.0]}
