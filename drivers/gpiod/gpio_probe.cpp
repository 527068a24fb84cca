#include "drivers/gpiod/gpio_probe.hpp"

#include <algorithm>

#include "runtime/core/device_order.hpp"

namespace imp::drivers {

std::vector<GpioChipInfo> probeGpioChips(GpioChips& chips) {
  std::vector<std::string> names = chips.names();
  std::sort(names.begin(), names.end(), deviceOrderLess);
  std::vector<GpioChipInfo> out;
  for (const std::string& name : names) {
    auto chip = chips.read(name);
    if (chip) {
      out.push_back(std::move(*chip));
      continue;
    }
    GpioChipInfo failed;
    failed.name = name;
    failed.error = chip.error().message;
    out.push_back(std::move(failed));
  }
  return out;
}

}  // namespace imp::drivers
