#pragma once
// The HMD view of `imp calibrate haptic`: the rig's camera frames as they fall due, the
// calibration guide drawn on them (CalibrationGuide: the asked-for corner as
// a flashing red ring), shown on the rig's display - the HMD, a window, or PNG files
// with the file display. The calibration reads the haptic device a thousand times a
// second and calls update() each time; a frame is taken only when one is due, so the
// readings are held up at most by one frame's tracking and drawing (a button press
// lasts far longer). The first lit, tracked view of each point is also kept as
// `DIR/point_NN.png` for the record.
#include <memory>
#include <optional>
#include <string>

#include "hal/param_tree.hpp"
#include "runtime/pipeline/calibration_guide.hpp"
#include "runtime/pipeline/frame_source.hpp"
#include "runtime/pipeline/rig.hpp"

namespace imp::pipeline {

class CalibrationGuideFeed {
 public:
  // Starts the rig's camera and display. `snapshotDir` empty: no point snapshots.
  // `fastSim`: the simulated clock moves only with the caller (fast pace), so a frame is
  // waited for as long as it takes to render; else a frame not ready within 2 ms is
  // looked for again on a later reading.
  static Result<std::unique_ptr<CalibrationGuideFeed>> open(Rig& rig, const ParamNode& config,
                                                            const product::Board& board, std::string snapshotDir,
                                                            bool fastSim);
  CalibrationGuideFeed(const CalibrationGuideFeed&) = delete;
  CalibrationGuideFeed& operator=(const CalibrationGuideFeed&) = delete;
  ~CalibrationGuideFeed();

  // `t`: seconds since the calibration began (device time). Shows every frame due.
  Status update(double t, const haptics::CalibrationSession& session);

  std::uint64_t framesShown() const { return shown_; }
  std::uint64_t framesTracked() const { return guide_.trackedFrames(); }
  std::size_t snapshots() const { return snapshots_; }

 private:
  CalibrationGuideFeed(Rig& rig, CalibrationGuide guide, std::string snapshotDir, bool fastSim);
  Status show(const StereoFrame& frame, double t, const haptics::CalibrationSession& session);
  Status snapshot(const ImageView& left, std::size_t point);

  Rig& rig_;
  FrameSource frames_;
  CalibrationGuide guide_;
  std::string snapshotDir_;
  bool fastSim_;
  double periodS_ = 1.0 / 30;
  double nextFrameS_ = 0;
  std::uint64_t shown_ = 0;
  std::size_t snapshots_ = 0;
  std::optional<std::size_t> snappedPoint_;  // the last point a snapshot was kept of
};

}  // namespace imp::pipeline
