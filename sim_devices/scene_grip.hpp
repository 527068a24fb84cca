#pragma once
// The participant's gloved hand holding the haptic device's stylus (dissertation 6.5.2,
// 6.6.1): `scenario.haptic.grip`, drawn by the simulated camera wherever the arm puts the
// stylus, so that the camouflage's hand paths (mask H from segmentation, the hand drawn
// in front of the virtual tool's handle, the hand shifted by S) run on real pixels.
//
// A power grip round the lower part of the stylus: the palm on the side of the handle that
// faces up and towards the participant, the thumb over the handle's upper end, the fingers
// curled along its side, then the wrist and the forearm running back towards the
// participant's seat (-y of the board, slightly upwards) out of the view. The glove is a
// long one: the whole visible arm is hand, as a bare arm is to the skin segmentation of
// 6.5.2, so all of it is moved by S. (A sleeve of another colour would stay where it was
// seen while the IBR rebuilds the proxy triangles round mask R over it.)
#include <Eigen/Geometry>
#include <array>

#include "hal/param_tree.hpp"
#include "sim_devices/scenario_values.hpp"

namespace imp::sim {

struct SceneGrip {
  bool present = false;  // no `haptic.grip`: the stylus is drawn without a hand
  Rgb color{40, 170, 70};
  double palmRadius = 0.019;
  // Where the hand closes round the stylus: metres up the stylus from its tip.
  double gripFrom = 0.008, gripTo = 0.050;
};

// One capsule of the grip, board frame.
struct GripPart {
  Eigen::Vector3d a, b;
  double radius = 0;
  double gain = 1;  // on the glove's colour: a little shading per part
};

inline constexpr std::size_t kGripParts = 5;

// `haptic.grip: {color_rgb, palm_radius, from_m, to_m}` (all optional); `true` alone
// takes the defaults.
Status parseGrip(const ParamNode& node, SceneGrip& out);

// The grip's capsules, board frame, for the stylus tip frame T_board_tip as the device's
// KinematicChain puts it (the tip at its origin) and `stylusUp`, the unit vector from the
// tip up the stylus in that frame.
std::array<GripPart, kGripParts> gripParts(const SceneGrip& grip, const Eigen::Isometry3d& T_board_tip,
                                           const Eigen::Vector3d& stylusUp);

}  // namespace imp::sim
