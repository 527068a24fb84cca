#include "sim_devices/scenario_values.hpp"

namespace imp::sim {

Result<Rgb> parseRgb(const ParamNode& node, std::string_view key, Rgb fallback) {
  const ParamNode* child = node.find(key);
  if (child == nullptr) return fallback;
  auto v = child->asNumbers(3);
  if (!v) return std::unexpected(v.error());
  Rgb rgb{};
  for (int i = 0; i < 3; ++i) {
    if ((*v)[i] < 0 || (*v)[i] > 255) return child->error("colour components must be 0..255");
    rgb[i] = static_cast<std::uint8_t>((*v)[i]);
  }
  return rgb;
}

Result<double> positive(const ParamNode& node, std::string_view key, double fallback) {
  auto v = node.getOr<double>(key, fallback);
  if (!v) return v;
  if (*v <= 0) return node.at(key).value()->error("must be > 0");
  return v;
}

}  // namespace imp::sim
