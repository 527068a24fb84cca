# The visuo-haptic demo of dissertation §6.7: a wrench as the virtual tool, the desk and
# a box as the counterparts of real objects (felt, not drawn: the camera shows the real
# ones), and a few dynamic virtual objects on the desk that the wrench can push.
# Board frame: x right, y away from the participant, z up; metres, kilograms.
gravity: [0, 0, -9.81]
tool:
  name: wrench
  mass_kg: 0.10                # centre of mass and inertia from the shapes (uniform density)
  linear_damping: 0.05         # a little air: the tool does not drift when let go
  angular_damping: 0.05
  friction: 0.6
  color_rgb: [176, 180, 188]
  # Tool frame = the stylus tip's frame (the coupling point is its origin). On the sim arm
  # the stylus runs from the tip up to the gimbal along u = (0, 0.5, 0.866) of this frame,
  # nearly vertical, so the grip runs along u (rpy -30 deg about x turns z onto u) and the
  # open jaws hang below the tip.
  shapes:
    - {shape: box, size: [0.014, 0.005, 0.110], position: [0.0, 0.0375, 0.0650], rpy_deg: [-30, 0, 0]}   # grip
    - {shape: box, size: [0.034, 0.006, 0.016], position: [0.0, 0.0000, 0.0000], rpy_deg: [-30, 0, 0]}   # head
    - {shape: box, size: [0.008, 0.006, 0.018], position: [-0.013, -0.0085, -0.0147], rpy_deg: [-30, 0, 0]}  # jaw
    - {shape: box, size: [0.008, 0.006, 0.018], position: [ 0.013, -0.0085, -0.0147], rpy_deg: [-30, 0, 0]}  # jaw
  mesh: {file: wrench.gltf}    # drawn with this body (the same shapes, bevelled); without it, the shapes
real:                          # static counterparts of the real objects
  - {name: desk, shape: plane, normal: [0, 0, 1], offset: 0.0, friction: 0.7}
  # The hot mixer's rapid prototype (config/prototypes/hot-mixer.yaml: its body, 0.30 x 0.20 x
  # 0.10 m under the panel at z = 0.10, centred at (0, 0.06)): the "red box" of §6.7.
  - {name: hot-mixer box, shape: box, size: [0.30, 0.20, 0.10], position: [0.0, 0.06, 0.05], friction: 0.6}
objects:                       # dynamic virtual objects, drawn by the compositor
  - {name: cube, shape: box, size: [0.035, 0.035, 0.035], position: [0.24, 0.015, 0.0176], mass_kg: 0.04,
     friction: 0.5, color_rgb: [200, 40, 40]}
  - {name: can, shape: cylinder, radius: 0.018, length: 0.06, position: [0.20, 0.12, 0.0301], mass_kg: 0.05,
     friction: 0.5, color_rgb: [40, 90, 200]}
  - {name: ball, shape: sphere, radius: 0.015, position: [0.28, 0.09, 0.0151], mass_kg: 0.02,
     friction: 0.4, restitution: 0.3, color_rgb: [230, 190, 30]}
