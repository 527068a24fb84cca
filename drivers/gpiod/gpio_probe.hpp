#pragma once
// What GPIO chips there are, for `imp devices` (like `gpiodetect` + `gpioinfo`): each
// chip's name, label and lines, with the line names and who holds them, so that a rig
// config's chip and offsets can be read off. The chip access is behind GpioChips: the
// libgpiod 1.6 one in libgpiod_lines.cpp, a fake in tests. Plain structs: the app
// includes this header without libgpiod's.
#include <memory>
#include <string>
#include <vector>

#include "hal/result.hpp"
#include "runtime/core/json.hpp"

namespace imp::drivers {

struct GpioLineInfo {
  unsigned offset = 0;
  std::string name;      // from the device tree / ACPI; often empty
  std::string consumer;  // who requested it; empty when free
  bool used = false;     // requested by someone (the kernel included)
  bool output = false;
  bool activeLow = false;
};

struct GpioChipInfo {
  std::string name;   // gpiochip0
  std::string label;  // the driver's, e.g. "pinctrl-bcm2711"
  unsigned lineCount = 0;
  std::vector<GpioLineInfo> lines;
  std::string error;  // why it could not be read; empty when it was
};

class GpioChips {
 public:
  virtual ~GpioChips() = default;
  virtual std::vector<std::string> names() = 0;  // gpiochip* in /dev, in any order
  virtual Result<GpioChipInfo> read(const std::string& name) = 0;
};

std::unique_ptr<GpioChips> libgpiodChips();

// Every chip in chip-number order; one that cannot be read is listed with its error.
std::vector<GpioChipInfo> probeGpioChips(GpioChips& chips);

// `imp devices`' lines for them (gpio_probe_report.cpp): each chip's label and line count,
// and its lines worth a look (named or taken) with who holds them.
std::string gpioChipsText(const std::vector<GpioChipInfo>& found);
// One chip: {"name", "label", "lines", "line_info"}, or {"name", "error"}.
json::Json gpioChipJson(const GpioChipInfo& chip);

}  // namespace imp::drivers
