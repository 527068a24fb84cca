#include "runtime/vhmr/tool_model.hpp"

#include "runtime/core/geometry_params.hpp"
#include "runtime/vhmr/capsule_raster.hpp"

namespace imp::vhmr {
namespace {

Result<ToolCapsule> parseCapsule(const ParamNode& parent, std::string_view key) {
  auto node = parent.at(key);
  if (!node) return std::unexpected(node.error());
  const ParamNode& n = **node;
  if (auto s = n.checkKeys({"from", "to", "radius"}); !s) return std::unexpected(s.error());
  ToolCapsule c;
  auto from = config::parseVector3(n, "from");
  if (!from) return std::unexpected(from.error());
  auto to = config::parseVector3(n, "to");
  if (!to) return std::unexpected(to.error());
  auto radius = n.get<double>("radius");
  if (!radius) return std::unexpected(radius.error());
  if (!(*radius > 0 && *radius < 0.1)) return n.at("radius").value()->error("must be in (0, 0.1) m");
  c.from = *from;
  c.to = *to;
  c.radius = *radius;
  return c;
}

}  // namespace

Result<ToolModel> parseToolModel(const ParamNode& node) {
  ToolModel t;
  if (node.isNull()) return t;
  if (auto s = node.checkKeys({"color_rgb", "handle", "shaft"}); !s) return std::unexpected(s.error());
  auto handle = parseCapsule(node, "handle");
  if (!handle) return std::unexpected(handle.error());
  auto shaft = parseCapsule(node, "shaft");
  if (!shaft) return std::unexpected(shaft.error());
  if (node.find("color_rgb") != nullptr) {
    auto rgb = config::parseVector3(node, "color_rgb");
    if (!rgb) return std::unexpected(rgb.error());
    if ((rgb->array() < 0).any() || (rgb->array() > 255).any())
      return node.at("color_rgb").value()->error("each channel must be 0..255");
    for (int i = 0; i < 3; ++i) t.rgb[i] = static_cast<std::uint8_t>((*rgb)[i]);
  }
  t.present = true;
  t.handle = *handle;
  t.shaft = *shaft;
  return t;
}

void toolMasks(const ToolModel& tool, const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_tool,
               cv::Mat& handle, cv::Mat& notHandle) {
  for (cv::Mat* m : {&handle, &notHandle}) {
    m->create(intr.height, intr.width, CV_8U);
    m->setTo(0);
  }
  stampToolMasks(tool, intr, T_cam_tool, handle, notHandle);
}

cv::Rect stampToolMasks(const ToolModel& tool, const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_tool,
                        cv::Mat& handle, cv::Mat& notHandle) {
  if (!tool.present) return {};
  const CapsuleRaster raster(intr);
  raster.capsule(handle, T_cam_tool * tool.handle.from, T_cam_tool * tool.handle.to, tool.handle.radius, 255);
  raster.capsule(notHandle, T_cam_tool * tool.shaft.from, T_cam_tool * tool.shaft.to, tool.shaft.radius, 255);
  return raster.touched();
}

}  // namespace imp::vhmr
