#pragma once
// Which recorded frame a replay is at: the replay camera sets it as it hands out a
// frame, the replay switch and encoder hand out the events recorded with that frame
// (and any before it). Shared through the rig's context, so a replayed run sees its
// inputs in the frames it saw them in when it was recorded.
#include <atomic>
#include <cstdint>
#include <memory>

#include "hal/registry.hpp"

namespace imp::sim {

struct ReplayCursor {
  std::atomic<std::uint64_t> frame{0};  // the camera sequence of the newest frame handed out
  std::atomic<bool> started{false};     // no frame yet: no input either
};

inline Result<std::shared_ptr<ReplayCursor>> sharedReplayCursor(const DeviceRequest& request) {
  return request.context.shared<ReplayCursor>(
      "replay.cursor", []() -> Result<std::shared_ptr<ReplayCursor>> { return std::make_shared<ReplayCursor>(); });
}

}  // namespace imp::sim
