# The oven of dissertation 5.3 on the simulated rig: `imp run --config config/sim/oven.yaml`.
# The participant presses grill, sets 5:30 on the timer knob and presses start; the
# oven FMU ends cooking with the grill (mode 2, function 2, timer ~330 s).
rig: !include rig.yaml
board: !include ../boards/hot-mixer-desk.yaml
prototype: !include ../prototypes/oven.yaml
scenario: !include scenarios/oven-demo.yaml
vision: !include ../vision/green-glove.yaml
run:
  frames: 210          # 7 s at 30 Hz
  out: out
render:                # the compositor (OpenGL ES 3): camera, product, model state, hand in front
  enabled: true
  headless_platform: auto
  debug_overlay: false
  highlight_hovered: true
  hand_in_front: true
tracking:              # as config/sim/hot-mixer.yaml
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20
  full_frame_every: 15
  huber_px: 4
  filter: {enabled: false, min_cutoff_hz: 1.0, beta: 0.5}
