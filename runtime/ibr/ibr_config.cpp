#include "runtime/ibr/ibr_config.hpp"

#include <cmath>
#include <utility>

namespace imp::ibr {

std::string captureRangeProblem(CaptureKey key, double v) {
  switch (key) {
    case CaptureKey::MinMoveM: return std::isfinite(v) && v >= 0 ? "" : "must be a number >= 0 (metres)";
    case CaptureKey::MinTurnDeg: return v >= 0 && v <= 180 ? "" : "must be within [0, 180] degrees";
    case CaptureKey::MaxImages: return v >= 1 && v <= 2048 ? "" : "must be 1..2048";
    case CaptureKey::MaxRmsPx: return std::isfinite(v) && v > 0 ? "" : "must be > 0";
    case CaptureKey::PreviewEvery: return v >= 0 ? "" : "must be >= 0 (0: no previews)";
  }
  return "unknown setting";
}

Result<CaptureSettings> parseCaptureSettings(const ParamNode& node) {
  CaptureSettings c;
  if (node.isNull()) return c;
  if (auto s = node.checkKeys({"min_move_m", "min_turn_deg", "max_images", "eyes", "max_rms_px", "preview_every"}); !s)
    return std::unexpected(s.error());
  auto move = node.getOr<double>("min_move_m", c.minMoveM);
  auto turn = node.getOr<double>("min_turn_deg", c.minTurnDeg);
  auto rms = node.getOr<double>("max_rms_px", c.maxRmsPx);
  auto images = node.getOr<int>("max_images", c.maxImages);
  auto every = node.getOr<int>("preview_every", c.previewEvery);
  auto eyes = node.getOr<std::string>("eyes", "left");
  for (const Error* e : {move ? nullptr : &move.error(), turn ? nullptr : &turn.error(), rms ? nullptr : &rms.error(),
                         images ? nullptr : &images.error(), every ? nullptr : &every.error(),
                         eyes ? nullptr : &eyes.error()})
    if (e) return std::unexpected(*e);
  const std::pair<const char*, std::pair<CaptureKey, double>> checks[] = {
      {"min_move_m", {CaptureKey::MinMoveM, *move}},     {"min_turn_deg", {CaptureKey::MinTurnDeg, *turn}},
      {"max_rms_px", {CaptureKey::MaxRmsPx, *rms}},      {"max_images", {CaptureKey::MaxImages, *images}},
      {"preview_every", {CaptureKey::PreviewEvery, *every}}};
  for (const auto& [name, check] : checks)
    if (const std::string problem = captureRangeProblem(check.first, check.second); !problem.empty())
      return node.find(name)->error(problem);
  if (*eyes != "left" && *eyes != "both") return node.at("eyes").value()->error("expected left or both");
  c.minMoveM = *move;
  c.minTurnDeg = *turn;
  c.maxRmsPx = *rms;
  c.maxImages = *images;
  c.previewEvery = *every;
  c.bothEyes = *eyes == "both";
  return c;
}

Result<IbrConfig> parseIbrConfig(const ParamNode& node) {
  if (!node.isMap()) return node.error("expected a map {proxy, capture}");
  if (auto s = node.checkKeys({"proxy", "capture"}); !s) return std::unexpected(s.error());
  auto proxyNode = node.at("proxy");
  if (!proxyNode) return std::unexpected(proxyNode.error());
  auto proxy = ProxyMesh::parse(**proxyNode);
  if (!proxy) return std::unexpected(proxy.error());
  static const ParamNode none;
  const ParamNode* capture = node.find("capture");
  auto settings = parseCaptureSettings(capture != nullptr ? *capture : none);
  if (!settings) return std::unexpected(settings.error());
  return IbrConfig{std::move(*proxy), *settings};
}

}  // namespace imp::ibr
