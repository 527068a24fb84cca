#include "runtime/pipeline/raw_recording.hpp"

namespace imp::pipeline {

bool RawRecording::add(const CameraFrame& in) {
  if (failure_) return true;  // stopped already: told once, by the call that stopped it
  if (!recorder_) {
    auto r = Recorder::open(dir_, in.calibration);
    if (!r) return stop(r.error());
    recorder_.emplace(std::move(*r));
  }
  if (auto s = recorder_->writeInputs(in.frame.sequence, in.presses, in.turns); !s) return stop(s.error());
  if (in.frame.left.empty() || in.frame.right.empty()) return true;
  if (auto s = recorder_->write(in.frame); !s) return stop(s.error());
  frames_ = recorder_->count();
  return true;
}

bool RawRecording::stop(const Error& error) {
  failure_ = error.message;
  recorder_.reset();
  return false;
}

}  // namespace imp::pipeline
