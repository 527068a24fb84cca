#include "runtime/ibr/ibr_config.hpp"

namespace imp::ibr {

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
  if (*move < 0) return node.at("min_move_m").value()->error("must be >= 0");
  if (*turn < 0) return node.at("min_turn_deg").value()->error("must be >= 0");
  if (*rms <= 0) return node.at("max_rms_px").value()->error("must be > 0");
  if (*images < 1 || *images > 2048) return node.at("max_images").value()->error("must be 1..2048");
  if (*every < 0) return node.at("preview_every").value()->error("must be >= 0 (0: no previews)");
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
