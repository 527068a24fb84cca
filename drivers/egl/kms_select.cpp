#include "drivers/egl/kms_select.hpp"

#include <charconv>
#include <optional>

#include "drivers/egl/display_params.hpp"

namespace imp::drivers::egl {
namespace {

struct ModeSpec {
  int width = 0, height = 0;
  int refreshHz = 0;  // 0: any
};

bool parseInt(std::string_view text, int& out) {
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && p == end && out > 0;
}

// "800x600" or "800x600@60".
std::optional<ModeSpec> parseModeSpec(std::string_view text) {
  ModeSpec spec;
  const auto x = text.find('x');
  if (x == std::string_view::npos) return std::nullopt;
  const auto at = text.find('@', x);
  const std::string_view heightText = text.substr(x + 1, at == std::string_view::npos ? std::string_view::npos : at - x - 1);
  if (!parseInt(text.substr(0, x), spec.width) || !parseInt(heightText, spec.height)) return std::nullopt;
  if (at != std::string_view::npos && !parseInt(text.substr(at + 1), spec.refreshHz)) return std::nullopt;
  return spec;
}

std::string connectorList(const KmsResources& resources) {
  std::string list;
  for (const KmsConnector& c : resources.connectors) {
    if (!list.empty()) list.append(", ");
    list.append(c.name).append(c.connected ? " (connected)" : " (disconnected)");
  }
  return list.empty() ? "none" : list;
}

std::string modeList(const KmsConnector& connector) {
  std::string list;
  for (const KmsMode& m : connector.modes) {
    if (!list.empty()) list.append(", ");
    list.append(modeName(m));
  }
  return list;
}

}  // namespace

std::string modeName(const KmsMode& mode) {
  return std::to_string(mode.width) + "x" + std::to_string(mode.height) + "@" + std::to_string(mode.refreshHz);
}

Result<KmsConnector> selectConnector(const KmsResources& resources, const std::string& wanted,
                                     const std::string& devicePath, const ParamNode& device) {
  if (wanted == "auto") {
    for (const KmsConnector& c : resources.connectors)
      if (c.connected && !c.modes.empty()) return c;
    return keyError(device, "connector",
                    "no connected output on " + devicePath + " (connectors: " + connectorList(resources) + ")",
                    ErrorCode::Disconnected);
  }
  for (const KmsConnector& c : resources.connectors) {
    if (c.name != wanted) continue;
    if (!c.connected || c.modes.empty())
      return keyError(device, "connector", "'" + wanted + "' on " + devicePath + " is not connected",
                      ErrorCode::Disconnected);
    return c;
  }
  return keyError(device, "connector",
                  "no connector '" + wanted + "' on " + devicePath + " (connectors: " + connectorList(resources) + ")",
                  ErrorCode::NotFound);
}

Result<KmsMode> selectMode(const KmsConnector& connector, const std::string& wanted, const ParamNode& device) {
  if (connector.modes.empty())
    return keyError(device, "connector", "'" + connector.name + "' reports no modes", ErrorCode::Disconnected);
  if (wanted == "preferred") {
    for (const KmsMode& m : connector.modes)
      if (m.preferred) return m;
    return connector.modes.front();  // the kernel lists the best mode first
  }
  const auto spec = parseModeSpec(wanted);
  if (!spec) return keyError(device, "mode", "expected 'preferred', 'WIDTHxHEIGHT' or 'WIDTHxHEIGHT@HZ', got '" + wanted + "'");
  // Of the modes of that size: the preferred one, else the highest refresh.
  const KmsMode* best = nullptr;
  for (const KmsMode& m : connector.modes) {
    if (m.width != spec->width || m.height != spec->height) continue;
    if (spec->refreshHz != 0 && m.refreshHz != spec->refreshHz) continue;
    if (best == nullptr || (m.preferred && !best->preferred) ||
        (m.preferred == best->preferred && m.refreshHz > best->refreshHz))
      best = &m;
  }
  if (best != nullptr) return *best;
  return keyError(device, "mode", "'" + connector.name + "' has no mode " + wanted + " (modes: " + modeList(connector) + ")",
                  ErrorCode::NotFound);
}

Result<std::uint32_t> selectCrtc(const KmsResources& resources, const KmsConnector& connector) {
  auto encoder = [&](std::uint32_t id) -> const KmsEncoder* {
    for (const KmsEncoder& e : resources.encoders)
      if (e.id == id) return &e;
    return nullptr;
  };
  // Keeping the CRTC that drives it already avoids a full modeset on some hardware.
  if (const KmsEncoder* current = encoder(connector.encoderId); current != nullptr && current->crtcId != 0)
    return current->crtcId;
  auto inUse = [&](std::uint32_t crtc) {
    for (const KmsEncoder& e : resources.encoders)
      if (e.crtcId == crtc) return true;
    return false;
  };
  for (std::uint32_t id : connector.encoders) {
    const KmsEncoder* e = encoder(id);
    if (e == nullptr) continue;
    for (std::size_t i = 0; i < resources.crtcs.size() && i < 32; ++i)
      if ((e->possibleCrtcs & (1u << i)) != 0 && !inUse(resources.crtcs[i])) return resources.crtcs[i];
  }
  return fail(ErrorCode::Unsupported, "no free CRTC can drive connector '" + connector.name + "'");
}

}  // namespace imp::drivers::egl
