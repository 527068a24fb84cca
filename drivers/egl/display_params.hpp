#pragma once
// Config reading shared by the egl-window and egl-kms backends: every error names the
// key it is about, whether the key is in the file or was left to its default.
#include <string>
#include <string_view>

#include "hal/param_tree.hpp"

namespace imp::drivers::egl {

// "rig.yaml:12: devices.display.device: <message>"; with the key absent, the device
// node's place and the key's name.
inline std::unexpected<Error> keyError(const ParamNode& device, std::string_view key, const std::string& message,
                                       ErrorCode code = ErrorCode::InvalidArgument) {
  if (const ParamNode* node = device.find(key); node != nullptr) return node->error(message, code);
  std::string text(key);
  text.append(": ").append(message);
  return device.error(text, code);
}

// An int in [1, max] (pixel sizes).
inline Result<int> sizeParam(const ParamNode& device, std::string_view key, int fallback, int max = 16384) {
  auto value = device.getOr<int>(key, fallback);
  if (!value) return value;
  if (*value < 1 || *value > max) return keyError(device, key, "must be between 1 and " + std::to_string(max));
  return value;
}

}  // namespace imp::drivers::egl
