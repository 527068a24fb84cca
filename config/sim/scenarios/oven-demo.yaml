# What happens on the simulated rig: the participant looks at the oven's panel, presses
# grill with the gloved index finger (the micro-switch closes as the fingertip touches
# the panel), turns the timer knob 33 detents (5:30; 4 counts a detent) and presses start.
pace: realtime        # realtime: paced at the camera rate, like the behaviour model's clock; fast: as quick as the machine
seed: 7               # image noise
desk_color_rgb: [96, 84, 72]
head:                 # left camera pose, board frame; keyframes interpolated linearly
  keyframes:
    - {t: 0.0, position: [ 0.00, -0.38, 0.50], look_at: [0.0, 0.05, 0.08]}
    - {t: 3.5, position: [ 0.04, -0.36, 0.48], look_at: [0.0, 0.05, 0.08]}
    - {t: 7.0, position: [-0.02, -0.40, 0.52], look_at: [0.0, 0.05, 0.08]}
hand:
  color_rgb: [40, 170, 70]       # the glove's key colour
  finger_radius: 0.008
  finger_length: 0.075
  palm_radius: 0.028
  pointing: [-0.50, 0.75, -0.40] # knuckle -> fingertip, board frame
  fingertip:                     # the fingertip's keyframes, prototype frame
    - {t: 0.0, position: [ 0.100, -0.160, 0.080]}
    - {t: 0.8, position: [-0.075, -0.005, 0.020]}   # above grill
    - {t: 1.0, position: [-0.075, -0.005, 0.002]}   # touching it
    - {t: 1.3, position: [-0.075, -0.005, 0.020]}
    - {t: 2.0, position: [ 0.130, -0.060, 0.030]}   # beside the knob while it turns
    - {t: 4.6, position: [ 0.130, -0.060, 0.030]}
    - {t: 5.3, position: [-0.030, -0.075, 0.020]}   # above start
    - {t: 5.5, position: [-0.030, -0.075, 0.002]}
    - {t: 5.8, position: [-0.030, -0.075, 0.020]}
    - {t: 6.4, position: [ 0.120, -0.150, 0.060]}
switch:
  presses:                       # the micro-switch closes as the fingertip touches
    - {at: 1.00, hold: 0.20}
    - {at: 5.50, hold: 0.20}
encoder:
  turns:                         # 33 detents x 4 counts, at ~6 detents/s
    - {at: 2.20, duration: 2.20, counts: 132}
