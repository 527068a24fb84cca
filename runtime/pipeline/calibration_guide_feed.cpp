#include "runtime/pipeline/calibration_guide_feed.hpp"

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "runtime/core/image_mat.hpp"
#include "runtime/core/image_write.hpp"
#include "runtime/core/out_path.hpp"

namespace imp::pipeline {
namespace {

constexpr TimestampNs kFastWaitNs = 2'000'000'000;  // a simulated frame takes as long as it renders
constexpr TimestampNs kLiveWaitNs = 2'000'000;      // then the device is read again

Result<tracking::TrackingConfig> trackingConfig(const ParamNode& config) {
  const ParamNode* node = config.find("tracking");
  if (node == nullptr) return tracking::TrackingConfig{};
  return tracking::parseTrackingConfig(*node);
}

// A replay that ends is an error here, as any other camera failure: the calibration
// needs the view until its last point.
FrameSourceOptions sourceOptions() {
  FrameSourceOptions o;
  o.endAtRecordingEnd = false;
  o.tool = "calibrate haptic";
  return o;
}

}  // namespace

Result<std::unique_ptr<CalibrationGuideFeed>> CalibrationGuideFeed::open(Rig& rig, const ParamNode& config,
                                                                          const product::Board& board,
                                                                          std::string snapshotDir, bool fastSim) {
  if (!rig.camera || !rig.display)
    return fail(ErrorCode::NotFound, "calibrate haptic: the HMD view needs the rig's camera and display (--no-guide: console only)");
  auto tracking = trackingConfig(config);
  if (!tracking) return std::unexpected(tracking.error());
  auto detect = tracking::DetectStage::create(*tracking);
  if (!detect) return std::unexpected(detect.error());
  if (auto s = rig.camera->start(); !s)
    return fail(s.error().code, s.error().message + " (calibrate haptic --no-guide works without the HMD view)");
  if (auto s = rig.display->start(); !s) return std::unexpected(s.error());
  if (!snapshotDir.empty()) {
    // The snapshot folder itself (guide/ under --out-dir) is made without following a link
    // planted there (issue 30, hostile pass 4, case 23); its parent is the folder that was named.
    const std::filesystem::path dir = std::filesystem::path(snapshotDir).lexically_normal();
    const std::string parent = dir.has_parent_path() ? dir.parent_path().string() : ".";
    if (auto s = files::createFoldersNoFollow(parent, dir.filename().string()); !s) return std::unexpected(s.error());
  }
  CalibrationGuide guide(board, rig.camera->calibration(), *tracking, std::move(*detect));
  return std::unique_ptr<CalibrationGuideFeed>(
      new CalibrationGuideFeed(rig, std::move(guide), std::move(snapshotDir), fastSim));
}

CalibrationGuideFeed::CalibrationGuideFeed(Rig& rig, CalibrationGuide guide,
                                           std::string snapshotDir, bool fastSim)
    : rig_(rig), frames_(*rig.camera, sourceOptions()), guide_(std::move(guide)), snapshotDir_(std::move(snapshotDir)),
      fastSim_(fastSim) {
  const double fps = rig_.camera->mode().fps;
  if (fps > 0) periodS_ = 1.0 / fps;
}

CalibrationGuideFeed::~CalibrationGuideFeed() {
  (void)rig_.display->stop();
  (void)rig_.camera->stop();
}

Status CalibrationGuideFeed::update(double t, const haptics::CalibrationSession& session) {
  while (t >= nextFrameS_) {
    auto lease = frames_.nextWithin(fastSim_ ? kFastWaitNs : kLiveWaitNs);
    if (!lease) return std::unexpected(lease.error());
    if (!*lease) {
      nextFrameS_ = t + 0.002;  // the camera may come back; the device is read meanwhile
      return {};
    }
    if (auto s = show(***lease, t, session); !s) return s;
    // Live, a slow frame must not make the next ones pile up: due again one period on.
    nextFrameS_ = fastSim_ ? nextFrameS_ + periodS_ : std::max(nextFrameS_ + periodS_, t);
  }
  return {};
}

Status CalibrationGuideFeed::show(const StereoFrame& f, double t, const haptics::CalibrationSession& session) {
  const GuideScene scene{session.points(), session.currentIndex(), t};
  const std::array<ImageView, 2> eyes = guide_.process(f, scene);
  CompositedFrame out;
  out.left = eyes[0];
  out.right = eyes[1];
  out.captureTimestamp = f.timestampLeft;
  out.sequence = f.sequence;
  if (auto s = rig_.display->present(out); !s) return s;
  ++shown_;
  const bool fresh = !snappedPoint_ || *snappedPoint_ != scene.asked;
  if (fresh && !snapshotDir_.empty() && !session.done() && guide_.lastPose() && ringLit(t, guide_.settings().flashHz))
    return snapshot(eyes[0], scene.asked);
  return {};
}

Status CalibrationGuideFeed::snapshot(const ImageView& left, std::size_t point) {
  char name[32];
  std::snprintf(name, sizeof name, "/point_%02zu.png", point + 1);
  const std::string path = snapshotDir_ + name;
  if (auto s = files::writeImage(path, toMat(left)); !s) return s;
  snappedPoint_ = point;
  ++snapshots_;
  return {};
}

}  // namespace imp::pipeline
