#include "runtime/vhmr/device_mask.hpp"

#include "runtime/core/geometry_params.hpp"
#include "runtime/vhmr/capsule_raster.hpp"

namespace imp::vhmr {

Result<DeviceModel> parseDeviceModel(const ParamNode& node, KinematicChain chain) {
  DeviceModel m;
  m.chain = std::move(chain);
  if (m.chain.links.empty()) return node.error("the haptic device reports no kinematic chain to mask");
  if (auto s = node.checkKeys({"base", "base_block", "inflate_m", "inflate_px"}); !s) return std::unexpected(s.error());
  auto base = node.at("base");
  if (!base) return std::unexpected(base.error());
  auto pose = config::parsePose(**base);
  if (!pose) return std::unexpected(pose.error());
  m.T_board_base = *pose;
  if (node.find("base_block") != nullptr) {
    auto block = config::parseVector3(node, "base_block");
    if (!block) return std::unexpected(block.error());
    if ((block->array() < 0).any()) return node.at("base_block").value()->error("sizes must be >= 0");
    m.baseBlock = *block;
  }
  auto inflateM = node.getOr<double>("inflate_m", m.inflateM);
  if (!inflateM) return std::unexpected(inflateM.error());
  if (!(*inflateM >= 0 && *inflateM <= 0.05)) return node.at("inflate_m").value()->error("must be 0..0.05 m");
  auto inflatePx = node.getOr<int>("inflate_px", m.inflatePx);
  if (!inflatePx) return std::unexpected(inflatePx.error());
  if (*inflatePx < 0 || *inflatePx > 32) return node.at("inflate_px").value()->error("must be 0..32");
  m.inflateM = *inflateM;
  m.inflatePx = *inflatePx;
  return m;
}

void DeviceMasker::render(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board,
                          const HapticSample& sample, cv::Mat& out) {
  out.create(intr.height, intr.width, CV_8U);
  out.setTo(0);
  stamp(intr, T_cam_board, sample, out);
}

cv::Rect DeviceMasker::stamp(const CameraIntrinsics& intr, const Eigen::Isometry3d& T_cam_board,
                             const HapticSample& sample, cv::Mat& out) const {
  if (!sample.valid) return {};
  // inflate_px as the raster's margin: the outlines grown geometrically, no dilation pass.
  const CapsuleRaster raster(intr, 0.02, model_.inflatePx);
  const Eigen::Isometry3d T_cam_base = T_cam_board * model_.T_board_base;
  const double grow = model_.inflateM;
  if ((model_.baseBlock.array() > 0).all()) {
    Eigen::Isometry3d T_cam_block = T_cam_base;
    T_cam_block.translate(Eigen::Vector3d(0, 0, -grow));
    raster.box(out, T_cam_block, model_.baseBlock + Eigen::Vector3d::Constant(2 * grow), 255);
  }
  const auto poses = linkPoses(model_.chain, sample.jointAngles);
  for (std::size_t i = 0; i < poses.size() && i < model_.chain.links.size(); ++i) {
    const HapticLink& link = model_.chain.links[i];
    const Eigen::Isometry3d T_cam_link = T_cam_base * poses[i];
    raster.capsule(out, T_cam_link.translation(), T_cam_link * link.end, link.radius + grow, 255);
  }
  return raster.touched();
}

}  // namespace imp::vhmr
