# What happens on the simulated rig in the haptic demo (dissertation §6.7): the participant
# looks at the desk right of the hot mixer and moves the stylus, holding the virtual wrench:
# down onto the desk and on pressing (the arm is too weak to stop the hand: the wrench stays
# on the desk and the hand sinks below it, Fig. 6.6), up, against the hot mixer's side,
# then through the virtual objects.
pace: fast            # fast: deterministic, as quick as the machine; realtime: the camera's rate
seed: 11
desk_color_rgb: [96, 84, 72]
head:                 # left camera pose, board frame
  keyframes:
    - {t: 0.0,  position: [0.10, -0.34, 0.46], look_at: [0.16, 0.06, 0.04]}
    - {t: 12.0, position: [0.14, -0.36, 0.44], look_at: [0.16, 0.06, 0.04]}
haptic:
  hand:               # where the hand pulls the stylus tip: the arm's base frame (see
    stiffness: 200    # config/calibration/sim-haptic.yaml: board = (0.40 + y, 0.06 - x, z))
    damping: 5
    targets:
      - {t: 0.0,  position: [ 0.00, -0.17,  0.06]}   # board (0.23, 0.06, 0.06)
      - {t: 1.5,  position: [ 0.00, -0.16,  0.06]}
      - {t: 2.5,  position: [ 0.00, -0.16, -0.04]}   # down through the desk: the wrench stops on it
      - {t: 5.0,  position: [ 0.00, -0.16, -0.04]}
      - {t: 6.0,  position: [ 0.00, -0.16,  0.08]}
      - {t: 7.0,  position: [ 0.00, -0.30,  0.08]}   # into the hot mixer's side (board x = 0.10)
      - {t: 8.5,  position: [ 0.00, -0.30,  0.08]}
      - {t: 9.0,  position: [ 0.00, -0.17,  0.05]}
      - {t: 10.0, position: [-0.05, -0.17,  0.02]}   # sweep across the desk, through the cube
      - {t: 11.0, position: [ 0.06, -0.17,  0.02]}
      - {t: 12.0, position: [ 0.00, -0.17,  0.06]}
  buttons:
    - {at: 3.0, hold: 0.5}
