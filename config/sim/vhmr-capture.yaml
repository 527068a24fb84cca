# Scene capture for the visuo-haptic desk (dissertation §6.3.1): the same room with the
# device off the desk, the head sweeping where the participant will look from.
#   imp capture-scene --config config/sim/vhmr-capture.yaml --out out/scene
# or, headless from a recording:
#   imp run --config config/sim/vhmr-capture.yaml --record out/capture-rec --pace fast
#   imp capture-scene --config config/sim/vhmr-capture.yaml --from out/capture-rec --out out/scene
rig: !include rig.yaml
board: !include ../boards/hot-mixer-desk.yaml
scenario: !include scenarios/haptic-desk-capture.yaml
ibr: !include ibr-haptic-desk.yaml
run:
  frames: 285          # 9.5 s at 30 Hz: the whole sweep
  out: out
tracking:
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20
  full_frame_every: 15
  huber_px: 4
