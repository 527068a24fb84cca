#include "runtime/vhmr/vhmr_settings.hpp"

namespace imp::vhmr {

Result<VhmrSettings> parseVhmrSettings(const ParamNode& node, KinematicChain chain) {
  if (auto s = node.checkKeys({"device", "tool", "dataset", "hand_margin_px"}); !s) return std::unexpected(s.error());
  VhmrSettings v;
  auto deviceNode = node.at("device");
  if (!deviceNode) return std::unexpected(deviceNode.error());
  auto device = parseDeviceModel(**deviceNode, std::move(chain));
  if (!device) return std::unexpected(device.error());
  v.device = std::move(*device);
  static const ParamNode none;
  const ParamNode* toolNode = node.find("tool");
  auto tool = parseToolModel(toolNode != nullptr ? *toolNode : none);
  if (!tool) return std::unexpected(tool.error());
  v.tool = *tool;
  auto dataset = node.getOr<std::string>("dataset", "");
  if (!dataset) return std::unexpected(dataset.error());
  v.dataset = *dataset;
  auto margin = node.getOr<int>("hand_margin_px", v.handMarginPx);
  if (!margin) return std::unexpected(margin.error());
  if (*margin < 0 || *margin > 16) return node.find("hand_margin_px")->error("must be in 0..16 pixels");
  v.handMarginPx = *margin;
  return v;
}

}  // namespace imp::vhmr
