#pragma once
// Records camera frames for the replay backend: DIR/left/NNNNNN.png,
// DIR/right/NNNNNN.png (lossless), DIR/index.csv and DIR/calibration.yaml - the
// format sim_devices/replay_camera.hpp reads - and the glove switch's and the knob's
// events in DIR/inputs.csv, each with the camera frame it was read in, which the
// replay switch and encoder (sim_devices/replay_inputs.hpp) hand out again with that frame.
#include <fstream>
#include <optional>
#include <span>
#include <string>

#include "hal/encoder.hpp"
#include "hal/stereo_camera.hpp"
#include "hal/switch.hpp"
#include "runtime/core/file_write.hpp"

namespace imp::pipeline {

class Recorder {
 public:
  static Result<Recorder> open(const std::string& dir, const StereoCalibration& calibration);
  Status write(const StereoFrame& frame);
  // The input events read in the frame with camera sequence `frame` (recorded or not).
  Status writeInputs(std::uint64_t frame, std::span<const SwitchEvent> presses, std::span<const EncoderEvent> turns);
  std::uint64_t count() const { return count_; }

 private:
  std::string dir_;
  std::optional<files::NewFile> indexFile_, inputsFile_;  // what the streams below write into
  std::ofstream index_, inputs_;
  std::uint64_t count_ = 0;
};

}  // namespace imp::pipeline
