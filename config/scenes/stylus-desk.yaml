# The visuo-haptic desk of dissertation ch. 6 (config/sim/vhmr.yaml): the virtual tool is a
# pen, the stylus's handle and a shaft that reaches 7 cm beyond the stylus tip, and the
# real desk is its counterpart. The shaft meets the desk while the physical stylus is still
# above it; the device, too weak to hold the hand, lets it sink on, and the separation
# vector S between the stylus and the pen on the desk is what the camouflage moves the
# drawn hand by (6.6.2). Board frame: x right, y away from the participant, z up; metres.
gravity: [0, 0, -9.81]
tool:
  name: pen
  mass_kg: 0.05
  linear_damping: 0.05
  angular_damping: 0.05
  friction: 0.5
  color_rgb: [205, 170, 60]
  # Tool frame = the stylus tip's frame; the stylus runs up from the tip along
  # u = (0, 0.5, 0.866), so each capsule's z is turned onto u (rpy -30 deg about x). These
  # are vhmr-masks.yaml's tool capsules: the handle from the tip 6 cm up the stylus, the
  # shaft 7 cm on from the tip, the other way.
  shapes:
    - {shape: capsule, radius: 0.010, length: 0.060, position: [0.0, 0.0150, 0.0260], rpy_deg: [-30, 0, 0]}    # handle
    - {shape: capsule, radius: 0.005, length: 0.0703, position: [0.0, -0.0175, -0.0305], rpy_deg: [-30, 0, 0]}  # shaft
real:
  - {name: desk, shape: plane, normal: [0, 0, 1], offset: 0.0, friction: 0.6}
