# The run of each simulated participant of `imp study simulate` (config/studies/
# oven-usability.yaml, simulate.run_config): the oven on the study's simulated rig,
# rendering off (the camera image with what the pipeline saw drawn on it). The
# scenario and the session come from each participant's plan (imp run --scenario, --session).
rig: !include rig-study.yaml
board: !include ../boards/hot-mixer-desk.yaml
prototype: !include ../prototypes/oven.yaml
vision: !include ../vision/green-glove.yaml
run:
  out: out
render:
  enabled: false
tracking:              # as config/sim/hot-mixer.yaml
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20
  full_frame_every: 15
  huber_px: 4
  filter: {enabled: false, min_cutoff_hz: 1.0, beta: 0.5}
