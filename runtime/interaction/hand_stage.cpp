#include "runtime/interaction/hand_stage.hpp"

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

HandStage::HandStage(const HandSettings& settings, const PrototypeModel& model, const StereoCalibration& calibration,
                     PoseSource& poses)
    : segmenter_(settings.segmentation),
      finders_{vision::FingertipFinder(settings.fingertip), vision::FingertipFinder(settings.fingertip)},
      caster_(model, calibration.left),
      poses_(poses) {}

Result<std::reference_wrapper<const HandOutput>> HandStage::process(const StereoFrame& frame) {
  const ImageView* images[2] = {&frame.left, &frame.right};
  for (int e = 0; e < 2; ++e) {
    const ImageView& img = *images[e];
    const std::size_t bytes = static_cast<std::size_t>(img.width) * std::max(0, img.height);
    if (masks_[e].size() != bytes) masks_[e].assign(bytes, 0);  // first frame or a mode change only
    const ImageView mask{img.width, img.height, static_cast<std::size_t>(img.width), PixelFormat::Gray8, masks_[e].data()};
    if (auto s = segmenter_.segment(img, mask); !s) return std::unexpected(s.error());
    out_.eyes[e].mask = mask;
    out_.eyes[e].tip = finders_[e].process(mask);
  }
  out_.hit = RayHit{};
  auto pose = poses_.cameraFromPrototype(frame, 0);
  out_.poseKnown = pose.has_value();
  if (pose && out_.eyes[0].tip.found) out_.hit = caster_.cast(out_.eyes[0].tip.px, *pose);
  return std::cref(out_);
}

}  // namespace imp::interaction
