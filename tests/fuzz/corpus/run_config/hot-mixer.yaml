# The embedded default run: the simulated rig with the hot-mixer prototype.
# `imp run` with no --config runs this; each part is its own readable file.
rig: !include rig.yaml
board: !include ../boards/hot-mixer-desk.yaml
prototype: !include ../prototypes/hot-mixer.yaml
scenario: !include scenarios/hot-mixer-press.yaml
vision: !include ../vision/green-glove.yaml
run:
  frames: 195          # 6.5 s at 30 Hz: power on, self-test, timer + twice, 70 degC, knob
  out: out
  # budget_hz: 90      # the CPU stages' deadline per frame; default: the camera's rate
render:                # the compositor (OpenGL ES 3): camera, product, model state, hand in front
  enabled: true        # false: the camera image with what the pipeline saw drawn on it (CPU)
  headless_platform: auto   # EGL for file/null displays: auto, surfaceless, device, default
  debug_overlay: false # also draw detected tags, fingertips and the status line
  highlight_hovered: true
  hand_in_front: true
  # model: {file: mixer-body.glb, position: [0, 0, 0], rpy_deg: [90, 0, 0]}  # glTF body
tracking:              # marker tracking (all optional): detector, ROI, LM, pose filter
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20   # grey levels of local contrast: above the cameras' noise
  full_frame_every: 15
  huber_px: 4
  filter: {enabled: false, min_cutoff_hz: 1.0, beta: 0.5}
