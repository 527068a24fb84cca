# The visuo-haptic desk of dissertation ch. 6 on the simulated rig: the room of
# haptic-desk-room.yaml, and the Omni-like arm standing on the desk between the board's
# tags, its stylus held by the participant's gloved hand (`haptic.grip`, drawn) and led by it
# (`haptic.hand`, the hand's pull on the tip). The head
# looks across the desk at the arm from the participant's seat and moves side to side.
pace: realtime
seed: 11
background: !include haptic-desk-room.yaml
head:
  keyframes:
    - {t: 0.0, position: [-0.10, -0.42, 0.46], look_at: [0.0, 0.16, 0.10]}
    - {t: 3.0, position: [ 0.10, -0.40, 0.44], look_at: [0.0, 0.16, 0.10]}
    - {t: 6.0, position: [-0.04, -0.45, 0.48], look_at: [0.0, 0.16, 0.10]}
haptic:
  base: {position: [0.0, 0.05, 0.0], rpy_deg: [0, 0, 0]}   # board frame; the arm reaches towards -y
  grip: {color_rgb: [40, 170, 70]}   # the gloved hand holding the stylus (sim_devices/scene_grip.hpp)
  hand:
    stiffness: 200
    damping: 5
    # Device base frame. The virtual pen's shaft (config/scenes/stylus-desk.yaml) meets the
    # desk when the tip is 6.6 cm up: the hand starts above that, presses down to 4 cm,
    # lifts off and comes back.
    targets:
      - {t: 0.0, position: [ 0.00, -0.17, 0.08]}
      - {t: 2.0, position: [ 0.06, -0.15, 0.04]}
      - {t: 4.0, position: [-0.06, -0.19, 0.09]}
      - {t: 6.0, position: [ 0.00, -0.17, 0.05]}
