# What happens on the simulated rig: the participant looks at the hot mixer,
# presses power, waits for the self-test (1.5 s), presses timer + twice and 70 degC
# with the gloved index finger (the micro-switch closes as the fingertip touches
# the panel), then turns the knob.
pace: realtime        # realtime: paced at the camera rate, like the behaviour model's clock; fast: as quick as the machine
seed: 7               # image noise
desk_color_rgb: [96, 84, 72]
head:                 # left camera pose, board frame; keyframes interpolated linearly
  keyframes:
    - {t: 0.0, position: [ 0.00, -0.38, 0.50], look_at: [0.0, 0.05, 0.08]}
    - {t: 3.2, position: [ 0.05, -0.36, 0.48], look_at: [0.0, 0.05, 0.08]}
    - {t: 6.5, position: [-0.03, -0.40, 0.52], look_at: [0.0, 0.05, 0.08]}
hand:
  color_rgb: [40, 170, 70]       # the glove's key colour
  finger_radius: 0.008
  finger_length: 0.075
  palm_radius: 0.028
  pointing: [-0.50, 0.75, -0.40] # knuckle -> fingertip, board frame
  fingertip:                     # the fingertip's keyframes, prototype frame
    - {t: 0.0, position: [ 0.100, -0.160, 0.080]}
    - {t: 0.8, position: [-0.115, -0.070, 0.020]}
    - {t: 1.0, position: [-0.115, -0.070, 0.002]}
    - {t: 1.3, position: [-0.115, -0.070, 0.020]}
    - {t: 2.8, position: [-0.035, -0.045, 0.020]}
    - {t: 3.0, position: [-0.035, -0.045, 0.002]}
    - {t: 3.25, position: [-0.035, -0.045, 0.015]}
    - {t: 3.5, position: [-0.035, -0.045, 0.002]}
    - {t: 3.8, position: [-0.035, -0.045, 0.020]}
    - {t: 4.3, position: [ 0.0125, -0.005, 0.020]}
    - {t: 4.5, position: [ 0.0125, -0.005, 0.002]}
    - {t: 4.8, position: [ 0.0125, -0.005, 0.020]}
    - {t: 5.3, position: [ 0.120, -0.150, 0.060]}
switch:
  presses:                       # the micro-switch closes as the fingertip touches
    - {at: 1.00, hold: 0.20}
    - {at: 3.00, hold: 0.15}
    - {at: 3.50, hold: 0.15}
    - {at: 4.50, hold: 0.20}
encoder:
  turns:
    - {at: 5.30, duration: 0.60, counts: 24}
haptic:
  hand:
    stiffness: 200
    damping: 5
    targets:
      - {t: 0.0, position: [0.0, 0.0, 0.0]}
