// Which event node a rig config means: pure logic, so the selection is tested without
// /dev/input.
#include <cstdio>

#include "drivers/evdev/evdev_source.hpp"

namespace imp::drivers {

bool evdevMatches(const EvdevIdentity& node, const EvdevSpec& spec) {
  if (!spec.name.empty() && node.name != spec.name) return false;
  if (spec.vendorId >= 0 && node.vendorId != spec.vendorId) return false;
  if (spec.productId >= 0 && node.productId != spec.productId) return false;
  return spec.path.empty() || node.path == spec.path;
}

// "'Griffin PowerMate' 077d:0410", or the path: names the device in errors, and is the
// key of the one reader a switch and a knob on it share (so `grab` is not part of it).
std::string describeSpec(const EvdevSpec& spec) {
  if (!spec.path.empty()) return spec.path;
  std::string s;
  if (!spec.name.empty()) s = "'" + spec.name + "'";
  if (spec.vendorId >= 0) {
    char ids[16];
    std::snprintf(ids, sizeof ids, "%04x:%04x", spec.vendorId, spec.productId);
    s += (s.empty() ? "" : " ") + std::string(ids);
  }
  return s;
}

}  // namespace imp::drivers
