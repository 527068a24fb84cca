#include "runtime/interaction/hand_stage.hpp"

#include "runtime/core/lens_model.hpp"

namespace imp::interaction {

Result<HandSettings> HandSettings::parse(const ParamNode& vision) {
  if (auto s = vision.checkKeys({"segmentation", "fingertip"}); !s) return std::unexpected(s.error());
  HandSettings out;
  auto seg = vision.at("segmentation");
  if (!seg) return std::unexpected(seg.error());
  auto key = vision::KeyColorParams::parse(**seg);
  if (!key) return std::unexpected(key.error());
  out.segmentation = *key;
  if (const ParamNode* tip = vision.find("fingertip")) {
    auto t = vision::FingertipParams::parse(*tip);
    if (!t) return std::unexpected(t.error());
    out.fingertip = *t;
  }
  return out;
}

std::optional<Eigen::Vector3d> triangulate(const StereoCalibration& c, const Eigen::Vector2d& leftPx,
                                           const Eigen::Vector2d& rightPx) {
  const Eigen::Vector2d nl = calibration::undistortNormalized(c.left, leftPx), nr = calibration::undistortNormalized(c.right, rightPx);
  // Both rays in the left camera's frame: the right camera sits at -R^T T.
  const Eigen::Vector3d o1 = Eigen::Vector3d::Zero(), d1 = Eigen::Vector3d(nl.x(), nl.y(), 1).normalized();
  const Eigen::Vector3d o2 = -c.R.transpose() * c.T, d2 = (c.R.transpose() * Eigen::Vector3d(nr.x(), nr.y(), 1)).normalized();
  const Eigen::Vector3d w = o1 - o2;
  const double b = d1.dot(d2), d = d1.dot(w), e = d2.dot(w), denom = 1 - b * b;
  if (denom < 1e-12) return std::nullopt;
  const double s = (b * e - d) / denom, t = (e - b * d) / denom;
  if (s <= 0 || t <= 0) return std::nullopt;
  return ((o1 + s * d1) + (o2 + t * d2)) / 2;
}

HandStage::HandStage(const HandSettings& settings, const product::Prototype& model, const StereoCalibration& calibration,
                     PoseSource& poses)
    : segmenter_(settings.segmentation),
      finders_{vision::FingertipFinder(settings.fingertip), vision::FingertipFinder(settings.fingertip)},
      fingertip_(settings.fingertip),
      caster_(model, calibration.left),
      calibration_(calibration),
      poses_(poses) {}

Result<std::reference_wrapper<const HandOutput>> HandStage::process(const StereoFrame& frame) {
  const ImageView* images[2] = {&frame.left, &frame.right};
  const CameraIntrinsics* intrinsics[2] = {&calibration_.left, &calibration_.right};
  std::optional<Eigen::Isometry3d> poses[2];
  for (int e = 0; e < 2; ++e) {
    const ImageView& img = *images[e];
    if (img.empty()) {  // that eye's camera is gone: no mask, no tip (the other eye still points)
      out_.eyes[e] = EyeHand{};
      continue;
    }
    const std::size_t bytes = static_cast<std::size_t>(img.width) * std::max(0, img.height);
    if (masks_[e].size() != bytes) masks_[e].assign(bytes, 0);  // first frame or a mode change only
    const ImageView mask{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, masks_[e].data()};
    if (auto s = segmenter_.segment(img, mask); !s) return std::unexpected(s.error());
    // k follows the prototype's distance; without a pose the last k stands.
    poses[e] = poses_.cameraFromPrototype(frame, e);
    if (poses[e]) finders_[e].setRunPx(fingertip_.runPxAt(intrinsics[e]->K(0, 0), poses[e]->translation().z()));
    out_.eyes[e].mask = mask;
    out_.eyes[e].tip = finders_[e].process(mask);
  }
  out_.tip3dFound = false;
  if (out_.eyes[0].tip.found && out_.eyes[1].tip.found) {
    if (auto p = triangulate(calibration_, out_.eyes[0].tip.px, out_.eyes[1].tip.px)) {
      out_.tip3dFound = true;
      out_.tipLeftCam = *p;
    }
  }
  out_.hit = RayHit{};
  out_.poseKnown = poses[0].has_value();
  if (poses[0] && out_.eyes[0].tip.found) out_.hit = caster_.cast(out_.eyes[0].tip.px, *poses[0]);
  return std::cref(out_);
}

}  // namespace imp::interaction
