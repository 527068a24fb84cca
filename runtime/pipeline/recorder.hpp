#pragma once
// Records camera frames for the replay backend: DIR/left/NNNNNN.png,
// DIR/right/NNNNNN.png (lossless), DIR/index.csv and DIR/calibration.yaml - the
// format sim_devices/replay_camera.hpp reads.
#include <fstream>
#include <string>

#include "hal/stereo_camera.hpp"

namespace imp::pipeline {

class Recorder {
 public:
  static Result<Recorder> open(const std::string& dir, const StereoCalibration& calibration);
  Status write(const StereoFrame& frame);
  std::uint64_t count() const { return count_; }

 private:
  std::string dir_;
  std::ofstream index_;
  std::uint64_t count_ = 0;
};

}  // namespace imp::pipeline
