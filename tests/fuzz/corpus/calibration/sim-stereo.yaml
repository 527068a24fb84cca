%YAML:1.0
---
# The simulated HMD camera pair: 800x600 like the CamAR (dissertation 4.2.3),
# 64 mm baseline, 1 degree toe-in per eye, mild barrel distortion.
image_width: 800
image_height: 600
camera_matrix_left: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 560., 0., 400., 0., 560., 300., 0., 0., 1. ]
distortion_coefficients_left: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.08, 0.02, 0., 0., 0. ]
camera_matrix_right: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 562., 0., 398., 0., 561., 302., 0., 0., 1. ]
distortion_coefficients_right: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.08, 0.02, 0., 0., 0. ]
# Rotation about y by -2 degrees (both eyes toed in by 1 degree), x_R = R x_L + T.
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.99939083, 0., 0.03489950, 0., 1., 0., -0.03489950, 0., 0.99939083 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.064, 0., 0. ]
