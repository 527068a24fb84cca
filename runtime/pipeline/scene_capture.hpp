// The scene capture of `imp capture-scene` (dissertation §6.3.1): with the haptic device off the desk, the
// camera moves over the region the participant will look from; the board is tracked as
// the frame loop tracks it (tracking::DetectStage and PoseStage), and each frame that
// adds a viewpoint is stored with its tracked pose. Every `preview_every` frames the
// current view is rebuilt by IBR from the images so far, beside the camera blend field
// (Fig. 6.1), as a PNG (and in a window with --window and a display); at the end, a
// coverage map of the captured viewpoints. From the rig's camera, or headless from a
// recording (`imp run --record DIR`, then `--from DIR`). Ground truth is never read.
#pragma once
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <opencv2/core.hpp>

#include "hal/param_tree.hpp"
#include "hal/stereo_camera.hpp"
#include "runtime/core/product/board.hpp"
#include "runtime/ibr/capture_selector.hpp"
#include "runtime/ibr/ibr_config.hpp"
#include "runtime/ibr/ibr_renderer.hpp"
#include "runtime/ibr/scene_dataset.hpp"
#include "runtime/tracking/frame_tracker.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::pipeline {

// Command-line overrides of `ibr.capture` (unset or empty: the config's).
struct CaptureOverrides {
  std::optional<int> maxImages, previewEvery;
  std::optional<double> minMoveM, minTurnDeg;
  std::string eyes;  // "left" or "both"
};

// What a capture reads from its run config: the board, `tracking`, and `ibr:` with the
// overrides applied (an override out of range is an error naming its option).
struct ScenePlan {
  product::Board board;
  tracking::TrackingConfig tracking;
  ibr::IbrConfig ibr;
};
Result<ScenePlan> planSceneCapture(const ParamNode& config, const CaptureOverrides& overrides);

struct CaptureOutput {
  std::string dir;             // the dataset folder (and its preview/)
  std::string source;          // where the frames come from, for the manifest
  std::FILE* report = stdout;  // the summary at the end (a benchmark keeps its stdout for JSON)
  std::function<void(const cv::Mat&)> showPreview;  // also shows each preview (a window); may be empty
};

class SceneCapture {
 public:
  // On the current GL context (the IBR renderer draws the previews there).
  static Result<std::unique_ptr<SceneCapture>> create(ScenePlan plan, const StereoCalibration& calibration,
                                                      CaptureOutput output);
  Status frame(const StereoFrame& f);
  Status finish(double seconds);

 private:
  SceneCapture(ScenePlan plan, tracking::DetectStage detect, ibr::DatasetWriter writer,
               std::unique_ptr<ibr::IbrRenderer> renderer, const StereoCalibration& calibration, CaptureOutput output);
  Status keep(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board, const tracking::TrackingResult& r);
  Status preview(const StereoFrame& f, const Eigen::Isometry3d& T_camL_board);

  struct Tallies {
    std::uint64_t frames = 0, tracked = 0;
    double lastPreviewPsnr = 0, lastPreviewMs = 0;
  };
  CaptureOutput output_;
  tracking::FrameTracker tracker_;
  ibr::IbrConfig ibr_;
  ibr::CaptureSelector selector_;
  ibr::DatasetWriter writer_;
  std::unique_ptr<ibr::IbrRenderer> renderer_;
  StereoCalibration calibration_;
  Tallies tallies_;
  cv::Mat lastPreview_;
};

// `frames` frames of `camera` (started; fewer when a recording ends first) through the
// capture, then the dataset, the coverage map and the summary written.
Status runSceneCapture(SceneCapture& capture, StereoCamera& camera, std::uint64_t frames);

}  // namespace imp::pipeline
