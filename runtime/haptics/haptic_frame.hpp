#pragma once
// What the haptic loop gives the frame loop, every servo tick, through a latest-value
// slot the frame loop reads each frame: the device's joint angles and where its base
// stands on the desk (to draw or hide the device, §6.6.3), the virtual tool's pose and
// the virtual objects' poses (to draw them, §6.7), and the separation vector S, the
// physical handle's position minus the virtual tool's (§6.6.2: the drawn hand is shifted
// by it so that it holds the tool where the tool is shown). Board frame, metres.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "hal/clock.hpp"
#include "hal/haptic_device.hpp"

namespace imp::haptics {

inline constexpr int kMaxVirtualObjects = 16;

// Eigen leaves a Transform uninitialised by default: every slot starts as the identity.
inline std::array<Eigen::Isometry3d, kMaxVirtualObjects> identityPoses() {
  std::array<Eigen::Isometry3d, kMaxVirtualObjects> poses;
  poses.fill(Eigen::Isometry3d::Identity());
  return poses;
}

struct HapticFrame {
  bool valid = false;         // false until the first tick that had a tool from the physics
  TimestampNs timestamp = 0;  // the servo tick, on the haptic loop's clock
  std::uint64_t tick = 0;
  int jointCount = 0;
  std::array<double, kMaxHapticJoints> jointAngles{};  // radians, as the device read them
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();    // the calibration
  Eigen::Isometry3d T_board_handle = Eigen::Isometry3d::Identity();  // the stylus tip
  Eigen::Isometry3d T_board_tool = Eigen::Isometry3d::Identity();    // the virtual tool
  Eigen::Vector3d separation = Eigen::Vector3d::Zero();  // S = handle - tool (positions)
  Eigen::Vector3d forceN = Eigen::Vector3d::Zero();      // on the user's hand, as applied
  std::uint32_t buttons = 0;
  bool forceEnabled = false;  // forces are on: no stall, the ramp has begun
  int objectCount = 0;
  std::array<Eigen::Isometry3d, kMaxVirtualObjects> T_board_objects = identityPoses();  // the scene's order
};

}  // namespace imp::haptics
