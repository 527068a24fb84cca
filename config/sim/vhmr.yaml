# The visuo-haptic desk (dissertation ch. 6) on the simulated rig: the tag board on a
# wooden desk in a room (wall, pictures, box, shelf of books) and the Omni-like arm on
# the desk; the camera's ground truth carries the device silhouette and the view without
# the device. `imp capture-scene --config vhmr-capture.yaml --out out/scene` captures the
# background first; `imp run` then erases the device (vhmr-masks.yaml's dataset) while the
# frame allows it (on llvmpipe it does not at 30 Hz: --no-degrade shows it on every frame),
# draws the virtual pen where the haptic loop's physics holds it on the desk, and the hand
# holding the stylus moved by S onto it.
rig: !include rig-vhmr.yaml
board: !include ../boards/hot-mixer-desk.yaml
scenario: !include scenarios/haptic-desk.yaml
ibr: !include ibr-haptic-desk.yaml
vhmr: !include vhmr-masks.yaml
vision: !include ../vision/green-glove.yaml   # how the camouflage finds the hand on the stylus (mask H)
haptics:               # the haptic loop: the pen the hand feels on the desk, and S for the camouflage
  scene: ../scenes/stylus-desk.yaml
  calibration: ../calibration/sim-haptic-desk.yaml
  servo_hz: 1000
  physics_hz: 1000
  coupling:
    stiffness_n_per_m: 600
    damping_ns_per_m: 4
    orientation: {frequency_hz: 15, damping_ratio: 0.7}
  ramp_s: 0.5
  watchdog: {servo_stall_ms: 0.5, physics_stall_ms: 0.75}
  realtime: {enabled: true, priority: 80, lock_memory: true}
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
