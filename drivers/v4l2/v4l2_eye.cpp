#include "drivers/v4l2/v4l2_eye.hpp"

#include "runtime/core/log.hpp"

namespace imp::drivers {

void V4l2Eye::lost(TimestampNs now, const Error& why, bool otherEyeOn) {
  capture_.reset();
  backoff_.lost(now);
  tries_ = 0;
  log::get("v4l2")->warn("{} camera lost ({}); {}, reopening {} in {:.2f} s", name_, why.message,
                         otherEyeOn ? "going on with the other eye" : "no camera left", config_.device,
                         nsToSeconds(backoff_.delay()));
}

bool V4l2Eye::reopenIfDue(TimestampNs now, bool streaming) {
  if (present()) return true;
  if (!backoff_.due(now)) return false;
  ++tries_;
  auto opened = V4l2Capture::open(io_, config_);
  Status started = opened ? Status{} : Status(std::unexpected(opened.error()));
  if (opened && streaming) started = (*opened)->start();
  if (!started) {
    backoff_.failed(now);
    // Debug, not warn: a camera that stays unplugged would repeat this every few seconds.
    log::get("v4l2")->debug("{} camera: reopening {} failed ({}); next try in {:.2f} s", name_, config_.device,
                            started.error().message, nsToSeconds(backoff_.delay()));
    return false;
  }
  capture_ = std::move(*opened);
  log::get("v4l2")->info("{} camera is back ({}), after {} tries", name_, config_.device, tries_);
  return true;
}

}  // namespace imp::drivers
