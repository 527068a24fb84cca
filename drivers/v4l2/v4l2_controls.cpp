#include "drivers/v4l2/v4l2_controls.hpp"

#include <linux/videodev2.h>

#include <cerrno>
#include <cstring>

#include "runtime/core/log.hpp"

namespace imp::drivers {
namespace {

const ConfigurableControl* configurable(std::uint32_t id) {
  for (const ConfigurableControl& k : configurableControls())
    if (k.id == id) return &k;
  return nullptr;
}

std::string unitOf(std::uint32_t id) {
  const ConfigurableControl* k = configurable(id);
  return k && *k->unitWords ? std::string(" (") + k->unitWords + ")" : "";
}

// Whether the camera has the control and takes the value; an implied auto mode the camera
// lacks is dropped (a camera without EXPOSURE_AUTO has no auto exposure to turn off).
Result<bool> check(V4l2Io& io, int fd, const std::string& device, const CameraControl& c) {
  v4l2_queryctrl q{};
  q.id = c.id;
  const bool absent = io.ioctl(fd, VIDIOC_QUERYCTRL, &q) != 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED);
  if (absent && c.implied) {
    log::get("v4l2")->debug("{}: no control {} to set; nothing to turn off", device, c.key);
    return false;
  }
  if (absent) return fail(ErrorCode::Unsupported, "controls." + c.key + ": " + device + " has no such control");
  if (q.flags & V4L2_CTRL_FLAG_READ_ONLY)
    return fail(ErrorCode::Unsupported, "controls." + c.key + ": read-only on " + device);
  if (q.type != V4L2_CTRL_TYPE_MENU && q.type != V4L2_CTRL_TYPE_BOOLEAN && (c.value < q.minimum || c.value > q.maximum))
    return fail(ErrorCode::InvalidArgument, "controls." + c.key + ": " + std::to_string(c.value) + " is outside " +
                                                device + "'s range " + std::to_string(q.minimum) + ".." +
                                                std::to_string(q.maximum) + unitOf(c.id));
  return true;
}

std::string failedControl(const v4l2_ext_controls& set, const std::vector<CameraControl>& sent) {
  // uvc_v4l2.c: error_idx is the failing control, or count when the request as a whole failed.
  return set.error_idx < sent.size() ? " at controls." + sent[set.error_idx].key : "";
}

void reportReadBack(V4l2Io& io, int fd, const std::string& device, const std::vector<CameraControl>& sent) {
  std::vector<v4l2_ext_control> got(sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) got[i].id = sent[i].id;
  v4l2_ext_controls get{};
  get.which = V4L2_CTRL_WHICH_CUR_VAL;
  get.count = static_cast<std::uint32_t>(got.size());
  get.controls = got.data();
  if (io.ioctl(fd, VIDIOC_G_EXT_CTRLS, &get) != 0) {
    log::get("v4l2")->warn("{}: controls set, but reading them back failed: {}", device, std::strerror(errno));
    return;
  }
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const std::int32_t value = got[i].value;  // a packed field: copied, not bound by reference
    if (value != sent[i].value)
      log::get("v4l2")->info("{}: controls.{} is {} (asked {}; the camera rounds to its step){}", device, sent[i].key,
                             value, sent[i].value, unitOf(sent[i].id));
  }
}

}  // namespace

const std::vector<ConfigurableControl>& configurableControls() {
  static const std::vector<ConfigurableControl> table = {
      {"exposure", V4L2_CID_EXPOSURE_ABSOLUTE, "100 us", "units of 100 us", V4L2_CID_EXPOSURE_AUTO, "exposure_auto",
       V4L2_EXPOSURE_MANUAL},
      {"white_balance", V4L2_CID_WHITE_BALANCE_TEMPERATURE, "K", "kelvin", V4L2_CID_AUTO_WHITE_BALANCE,
       "auto_white_balance", 0},
      {"gain", V4L2_CID_GAIN, "", "", 0, nullptr, 0},
      {"saturation", V4L2_CID_SATURATION, "", "", 0, nullptr, 0}};
  return table;
}

std::vector<CameraControl> withManualModes(const std::vector<CameraControl>& configured) {
  std::vector<CameraControl> out{{"exposure_auto_priority", V4L2_CID_EXPOSURE_AUTO_PRIORITY, 0, true}};
  for (const CameraControl& c : configured)
    if (const ConfigurableControl* k = configurable(c.id); k && k->autoId != 0)
      out.push_back({k->autoKey, k->autoId, k->manual, true});
  out.insert(out.end(), configured.begin(), configured.end());
  return out;
}

Status applyControls(V4l2Io& io, int fd, const std::string& device, const std::vector<CameraControl>& controls) {
  std::vector<CameraControl> sent;
  for (const CameraControl& c : controls) {
    auto present = check(io, fd, device, c);
    if (!present) return std::unexpected(present.error());
    if (*present) sent.push_back(c);
  }
  if (sent.empty()) return {};
  std::vector<v4l2_ext_control> values(sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) values[i].id = sent[i].id, values[i].value = sent[i].value;
  v4l2_ext_controls set{};
  set.which = V4L2_CTRL_WHICH_CUR_VAL;  // any control class in one request
  set.count = static_cast<std::uint32_t>(values.size());
  set.controls = values.data();
  if (io.ioctl(fd, VIDIOC_S_EXT_CTRLS, &set) != 0) {
    const int err = errno;
    const std::string hint = err == EACCES ? " (the control's auto mode is on)" : "";
    return fail(err == ENODEV ? ErrorCode::Disconnected : ErrorCode::Io,
                device + ": VIDIOC_S_EXT_CTRLS" + failedControl(set, sent) + ": " + std::strerror(err) + hint);
  }
  reportReadBack(io, fd, device, sent);
  return {};
}

}  // namespace imp::drivers
