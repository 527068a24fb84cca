#pragma once
// A camera's controls from the rig config (`controls: {exposure, white_balance, gain,
// saturation}`), written as one VIDIOC_S_EXT_CTRLS with the auto modes first - as
// libcamera's V4L2Device::setControls and `v4l2-ctl --set-ctrl` do. The order matters on
// UVC cameras: uvcvideo refuses a manual value whose auto mode is on with EACCES
// (uvc_ctrl.c, uvc_ctrl_is_accessible: a control with a master_id is writable only when
// the master, in the same request or else its current value, is master_manual), and
// older kernels silently ignore it. The key-colour segmentation (§3.3) needs exposure and
// white balance fixed, so a configured `exposure` brings EXPOSURE_AUTO = MANUAL and a
// configured `white_balance` brings AUTO_WHITE_BALANCE = 0 in front of it.
// Units (V4L2 ext-ctrls-camera.rst, uvc_ctrl.c's mappings): exposure in 100 us steps
// (EXPOSURE_ABSOLUTE), white balance in kelvin (WHITE_BALANCE_TEMPERATURE); gain and
// saturation in the camera's own units (`imp devices` lists their ranges).
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/v4l2/v4l2_io.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

// A control the rig config's `controls:` may set, its units, and the auto mode it needs
// off (uvc_ctrl.c's mappings: master_id, and master_manual, the value that means manual).
// One table for the config's keys, the write and `imp devices`' listing.
struct ConfigurableControl {
  const char* key;        // the rig config's name
  std::uint32_t id;       // V4L2_CID_*
  const char* unit;       // for listings: "100 us", "K", or "" (the camera's own units)
  const char* unitWords;  // for errors: "units of 100 us", "kelvin", or ""
  std::uint32_t autoId;   // its auto mode's control, 0 when it has none
  const char* autoKey;    // the auto mode's name in messages
  std::int32_t manual;    // the auto control's value meaning manual
};

// exposure, white_balance, gain, saturation - in that order.
const std::vector<ConfigurableControl>& configurableControls();

struct CameraControl {
  std::string key;  // the rig config's name ("exposure"), or the auto mode's ("exposure_auto")
  std::uint32_t id = 0;
  std::int32_t value = 0;
  bool implied = false;  // an auto mode we add: skipped, not refused, when the camera lacks it
};

// The configured controls with the auto modes they need in front, and
// EXPOSURE_AUTO_PRIORITY = 0 always: with it on, a UVC camera may lower its frame rate in
// low light (ext-ctrls-camera.rst), which would break the pairing of the two eyes.
std::vector<CameraControl> withManualModes(const std::vector<CameraControl>& configured);

// Checks each control exists (VIDIOC_QUERYCTRL) and its value is in range, writes them in one
// VIDIOC_S_EXT_CTRLS, and reads the values back (the driver rounds to its step). Errors name
// the device and the config key.
Status applyControls(V4l2Io& io, int fd, const std::string& device, const std::vector<CameraControl>& controls);

}  // namespace imp::drivers
