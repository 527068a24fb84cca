#pragma once
// Where a glove's switch and a knob's dial sit in a HID input report, from config:
// the switch as one bit of one byte, the dial as a signed relative byte. (The Griffin
// PowerMate sends [buttons, dial] too, but never through hidraw: the HID core ignores
// 077d:0410 and drivers/input/misc/powermate.c makes it an input device - backend
// evdev.) Pure logic, tested without a device.
#include <cstdint>
#include <optional>
#include <span>

namespace imp::drivers {

struct HidReportLayout {
  int reportId = -1;   // first byte must equal it when >= 0 (numbered reports)
  int switchByte = -1, switchBit = 0;  // -1: no switch in this report
  int dialByte = -1;                   // -1: no dial
  int minLength = 1;
};

struct HidReading {
  std::optional<bool> pressed;  // the switch level, when the report has it
  int dialDelta = 0;            // signed counts
};

// Nothing when the report is too short or another report id.
std::optional<HidReading> parseHidReport(std::span<const std::uint8_t> report, const HidReportLayout& layout);

}  // namespace imp::drivers
