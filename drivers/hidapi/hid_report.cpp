#include "drivers/hidapi/hid_report.hpp"

namespace imp::drivers {

std::optional<HidReading> parseHidReport(std::span<const std::uint8_t> r, const HidReportLayout& l) {
  if (static_cast<int>(r.size()) < l.minLength) return std::nullopt;
  if (l.reportId >= 0 && (r.empty() || r[0] != l.reportId)) return std::nullopt;
  HidReading out;
  if (l.switchByte >= 0) out.pressed = ((r[static_cast<std::size_t>(l.switchByte)] >> l.switchBit) & 1) != 0;
  if (l.dialByte >= 0) out.dialDelta = static_cast<std::int8_t>(r[static_cast<std::size_t>(l.dialByte)]);
  return out;
}

}  // namespace imp::drivers
