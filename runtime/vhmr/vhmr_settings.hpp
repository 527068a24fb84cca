#pragma once
// The `vhmr:` section of a run config (dissertation 6.5, 6.6): the device model for mask
// D, the virtual tool, and the scene capture the IBR rebuilds the background from.
//
//   vhmr:
//     device: {...}          # device_mask.hpp
//     tool: {...}            # tool_model.hpp; absent: no virtual tool
//     dataset: out/scene     # an `imp capture-scene` folder; absent: no IBR, plain video
//     hand_margin_px: 2      # H grown by this in R: the glove's edge the segmentation misses
#include <string>

#include "runtime/vhmr/device_mask.hpp"
#include "runtime/vhmr/tool_model.hpp"

namespace imp::vhmr {

struct VhmrSettings {
  DeviceModel device;
  ToolModel tool;
  std::string dataset;  // empty: none given
  int handMarginPx = 2;
};

// `chain` is the rig's haptic device's own (HapticDevice::kinematics()).
Result<VhmrSettings> parseVhmrSettings(const ParamNode& node, KinematicChain chain);

}  // namespace imp::vhmr
