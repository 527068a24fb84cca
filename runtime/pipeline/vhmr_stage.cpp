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

bool VhmrStage::prepare(const Eigen::Isometry3d& T_camL_board, const std::array<ImageView, 2>& hands) {
  slot_.refresh();
  const vhmr::HapticSample& sample = slot_.front();
  if (!sample.valid) return false;
  for (int e = 0; e < 2; ++e) {
    const Eigen::Isometry3d T_cam_board = e == 0 ? T_camL_board : Eigen::Isometry3d(calibration_.T_camR_camL() * T_camL_board);
    // A view of the hand stage's mask, not a copy: it stands until the next frame's hand.
    hands_[e] = hands[e].empty() ? cv::Mat() : toMat(hands[e]);
    vhmr::EyeMasks& m = masks_[e];
    masker_.build(e == 0 ? calibration_.left : calibration_.right, T_cam_board, hands_[e], sample, m);
    eyes_[e] = render::vhmrEyeFrom(m, T_cam_board, masker_.tool().present);
  }
  return true;
}

}  // namespace imp::pipeline
