#pragma once
// What the compositor needs of the haptic side each frame (dissertation 6.5.1, 6.6.2): the
// device's joint angles (to pose its kinematic model into mask D), the physical tool's pose
// and the separation vector S between the physical tool and its virtual instance (to draw
// the virtual tool and shift the hand). The haptic loop publishes it into a latest-value
// slot (runtime/core/triple_buffer.hpp) at its own rate; the frame loop reads the newest.
// Until the haptics branch publishes S, its producers put S = 0.
#include <Eigen/Geometry>
#include <array>

#include "hal/clock.hpp"
#include "hal/haptic_device.hpp"

namespace imp::vhmr {

struct HapticSample {
  bool valid = false;  // false: no device state yet - no mask D, no tool, no shift
  TimestampNs timestamp = 0;
  int jointCount = 0;
  std::array<double, kMaxHapticJoints> jointAngles{};
  // The physical tool (stylus tip frame) in the device base frame.
  Eigen::Isometry3d T_base_tool = Eigen::Isometry3d::Identity();
  // Virtual tool minus physical tool, device base frame, metres: where physics holds the
  // virtual tool on a wall the too weak device let the hand push through (6.6.2).
  Eigen::Vector3d separation = Eigen::Vector3d::Zero();

  // The virtual tool: the physical one moved by S.
  Eigen::Isometry3d T_base_virtualTool() const {
    Eigen::Isometry3d t = T_base_tool;
    t.translation() += separation;
    return t;
  }
};

// A sample from a device state, S = 0: what a rig without haptic rendering publishes.
inline HapticSample sampleFromState(const HapticState& state) {
  HapticSample s;
  s.valid = true;
  s.timestamp = state.timestamp;
  s.jointCount = state.jointCount;
  s.jointAngles = state.jointAngles;
  s.T_base_tool = state.T_base_tip;
  return s;
}

}  // namespace imp::vhmr
