#pragma once
// Plays back a recording made by `imp run --record DIR`: DIR/index.csv lists one
// stereo frame a line (sequence, both timestamps, dropped count, the two lossless
// PNG files) and DIR/calibration.yaml holds the calibration it was made with.
// Pixels, timestamps and sequence numbers come back exactly as recorded.
#include <memory>
#include <string>
#include <vector>

#include "hal/registry.hpp"
#include "runtime/core/frame_pool.hpp"
#include "sim_devices/replay_cursor.hpp"

namespace imp::sim {

struct RecordedFrame {
  std::uint64_t sequence = 0;
  TimestampNs timestampLeft = 0;
  TimestampNs timestampRight = 0;
  std::uint64_t droppedTotal = 0;
  std::string leftFile, rightFile;  // relative to the recording directory
  int line = 0;                     // in index.csv, for errors
};

// Parses DIR/index.csv; errors name the file and line: a row that does not parse, and
// timestamps that do not increase or jump by more than a minute (a corrupt row).
Result<std::vector<RecordedFrame>> readRecordingIndex(const std::string& dir);

class ReplayCamera final : public StereoCamera {
 public:
  static Result<std::unique_ptr<StereoCamera>> create(const DeviceRequest& request);
  static Result<std::unique_ptr<StereoCamera>> open(const std::string& name, const std::string& dir,
                                                    bool loop, bool realtime, int buffers);

  DeviceState state() const override { return life_.state(); }
  Status start() override;
  Status stop() override { return life_.toStopped(); }
  std::string describe() const override;
  std::vector<CameraMode> modes() const override { return {mode_}; }
  Status configure(const CameraMode& mode) override;
  CameraMode mode() const override { return mode_; }
  int bufferCount() const override { return pool_.size(); }
  const StereoCalibration& calibration() const override { return calib_; }
  Result<FrameLease> acquire(TimestampNs timeoutNs) override;

 private:
  ReplayCamera(std::string name, std::string dir) : life_(std::move(name)), dir_(std::move(dir)) {}

  Lifecycle life_;
  std::string dir_;
  std::vector<RecordedFrame> frames_;
  StereoCalibration calib_;
  CameraMode mode_;
  FramePool pool_;
  bool loop_ = false;
  bool realtime_ = false;
  int buffers_ = 4;
  std::shared_ptr<ReplayCursor> cursor_;  // null: no replay inputs in this rig
  std::size_t next_ = 0;
  TimestampNs playbackStartNs_ = 0;
};

}  // namespace imp::sim
