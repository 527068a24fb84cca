# The visuo-haptic demo (dissertation §6.7): the simulated rig with the haptic arm, the
# virtual wrench in the participant's hand, the desk and the hot mixer as real counterparts
# and three virtual objects. `imp run --config config/sim/haptic-demo.yaml` runs the haptic
# loop (servo + physics) beside the frame loop; the compositor draws the wrench and the
# objects where the physics has them; stats.json gains a `haptics` section.
rig: !include rig.yaml
board: !include ../boards/hot-mixer-desk.yaml
prototype: !include ../prototypes/hot-mixer.yaml
scenario: !include scenarios/haptic-demo.yaml
run:
  frames: 360          # 12 s at 30 Hz
  out: out/haptic-demo
render:
  enabled: true
tracking:
  min_white_black_diff: 20
haptics:
  scene: ../scenes/wrench-demo.yaml            # the tool, the real counterparts, the objects
  calibration: ../calibration/sim-haptic.yaml  # where the arm stands on the desk
  servo_hz: 1000       # 0: the device's nominal rate
  physics_hz: 1000
  coupling:            # the virtual coupling (Colgate 1995): what the hand feels of the tool
    stiffness_n_per_m: 600
    damping_ns_per_m: 4
    orientation: {frequency_hz: 15, damping_ratio: 0.7}   # the tool turns with the stylus
  ramp_s: 0.5          # forces ramp up at the start and after a stall
  watchdog: {servo_stall_ms: 0.5, physics_stall_ms: 0.75}
  realtime: {enabled: true, priority: 80, lock_memory: true}
