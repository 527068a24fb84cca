#pragma once
// What the camouflage needs of the haptic loop's latest frame, in the device base frame:
// the joint angles (mask D), the stylus as the physical tool, and S as the virtual tool
// minus the physical one. The haptic loop's own S is handle - tool in the board frame,
// so it is turned into the base frame and its sign flipped.
#include "runtime/haptics/haptic_frame.hpp"
#include "runtime/vhmr/haptic_sample.hpp"

namespace imp::pipeline {

inline vhmr::HapticSample sampleFromHapticFrame(const haptics::HapticFrame& f) {
  vhmr::HapticSample s;
  s.valid = f.valid;
  s.timestamp = f.timestamp;
  s.jointCount = f.jointCount;
  s.jointAngles = f.jointAngles;
  s.T_base_tool = f.T_board_base.inverse() * f.T_board_handle;
  s.separation = -(f.T_board_base.linear().transpose() * f.separation);
  return s;
}

}  // namespace imp::pipeline
