# The visuo-haptic desk (dissertation ch. 6) on the simulated rig: the tag board on a
# wooden desk in a room (wall, pictures, box, shelf of books) and the Omni-like arm on
# the desk; the camera's ground truth carries the device silhouette and the view without
# the device. `imp capture-scene --config vhmr-capture.yaml --out out/scene` captures the
# background first; `imp run` then erases the device (vhmr-masks.yaml's dataset) while the
# frame allows it (on llvmpipe it does not at 30 Hz: --no-degrade shows it on every frame).
rig: !include rig-vhmr.yaml
board: !include ../boards/hot-mixer-desk.yaml
scenario: !include scenarios/haptic-desk.yaml
ibr: !include ibr-haptic-desk.yaml
vhmr: !include vhmr-masks.yaml
vision: !include ../vision/green-glove.yaml   # how the camouflage finds the hand on the stylus (mask H)
run:
  frames: 180          # 6 s at 30 Hz
  out: out
tracking:
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20
  full_frame_every: 15
  search: tiles        # no whole-frame search on any frame: the CPU stages stay under 5 ms at 90 Hz
  huber_px: 4
