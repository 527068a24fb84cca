#include "runtime/pipeline/vhmr_stage.hpp"

#include "runtime/core/image_mat.hpp"

namespace imp::pipeline {

Result<std::unique_ptr<VhmrStage>> VhmrStage::create(const vhmr::VhmrSettings& settings,
                                                    const StereoCalibration& calibration,
                                                    render::Compositor& compositor) {
  auto ds = ibr::SceneDataset::load(settings.dataset);
  if (!ds) return std::unexpected(ds.error());
  if (ds->views.empty()) return fail(ErrorCode::InvalidArgument, settings.dataset + ": the capture holds no image");
  std::unique_ptr<VhmrStage> stage(new VhmrStage(settings, calibration));
  auto ibr = ibr::IbrRenderer::create(calibration, ds->proxy, static_cast<int>(ds->views.size()));
  if (!ibr) return std::unexpected(ibr.error());
  stage->ibr_ = std::move(*ibr);
  if (auto s = stage->ibr_->addDataset(*ds); !s) return std::unexpected(s.error());
  if (auto s = compositor.enableVhmr(*stage->ibr_, settings.tool); !s) return std::unexpected(s.error());
  stage->images_ = ds->views.size();
  stage->slot_.reset(vhmr::HapticSample{});
  return stage;
}

// H of one eye: a view of the hand stage's mask (it stands until the next frame's hand),
// else the stage's own segmentation of the camera image, else none.
cv::Mat VhmrStage::handOf(int e, const ImageView& hand, const ImageView& camera) {
  if (!hand.empty()) return toMat(hand);
  if (!segmenter_ || camera.empty()) return {};
  ownHands_[e].create(camera.height, camera.width, CV_8U);
  if (!segmenter_->segment(camera, toView(ownHands_[e], PixelFormat::Gray8))) return {};
  return ownHands_[e];
}

bool VhmrStage::prepare(const Eigen::Isometry3d& T_camL_board, const std::array<ImageView, 2>& hands,
                        const std::array<ImageView, 2>& cameras) {
  slot_.refresh();
  const vhmr::HapticSample& sample = slot_.front();
  if (!sample.valid) return false;
  // Each eye on its own core (runtime/core/eye_pair.hpp): its H, then its masks.
  auto eyeWork = [&](int e) {
    const Eigen::Isometry3d T_cam_board = e == 0 ? T_camL_board : Eigen::Isometry3d(calibration_.T_camR_camL() * T_camL_board);
    hands_[e] = handOf(e, hands[e], cameras[e]);
    masker_.build(e == 0 ? calibration_.left : calibration_.right, T_cam_board, hands_[e], sample, masks_[e]);
    eyes_[e] = render::vhmrEyeFrom(masks_[e], T_cam_board, masker_.tool().present);
  };
  eyePair_.run(eyeWork);
  handSeen_ = !masks_[0].handBox.empty() || !masks_[1].handBox.empty();
  return true;
}

}  // namespace imp::pipeline
