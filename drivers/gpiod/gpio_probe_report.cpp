// `imp devices`' lines and JSON for the GPIO chips probeGpioChips found.
#include "drivers/gpiod/gpio_probe.hpp"

namespace imp::drivers {

std::string gpioChipsText(const std::vector<GpioChipInfo>& found) {
  std::string out;
  for (const GpioChipInfo& c : found) {
    out.append("  ").append(c.name);
    if (!c.error.empty()) {
      out.append(": ").append(c.error).append("\n");
      continue;
    }
    out.append("  [").append(c.label).append("]  ").append(std::to_string(c.lineCount)).append(" lines\n");
    for (const GpioLineInfo& l : c.lines) {  // the ones worth a look: named or taken
      if (l.name.empty() && !l.used) continue;
      out.append("    line ").append(std::to_string(l.offset));
      if (!l.name.empty()) out.append("  \"").append(l.name).append("\"");
      if (l.used) out.append("  used by \"").append(l.consumer).append("\"");
      out.append(l.output ? "  output" : "  input").append(l.activeLow ? "  active-low" : "").append("\n");
    }
  }
  return out;
}

json::Json gpioChipJson(const GpioChipInfo& c) {
  json::Json out = {{"name", c.name}};
  if (!c.error.empty()) {
    out["error"] = c.error;
    return out;
  }
  out["label"] = c.label;
  out["lines"] = c.lineCount;
  out["line_info"] = json::Json::array();
  for (const GpioLineInfo& l : c.lines)
    out["line_info"].push_back({{"offset", l.offset}, {"name", l.name},     {"consumer", l.consumer},
                                {"used", l.used},     {"output", l.output}, {"active_low", l.activeLow}});
  return out;
}

}  // namespace imp::drivers
