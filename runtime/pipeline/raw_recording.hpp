#pragma once
// A recording that starts at a frame of a running loop rather than with the run: a study
// session's raw/ folder (the Recorder's layout, which `imp replay` plays back), fed by
// LoopHooks::onCameraFrame from the session's first frame to its last. The Recorder opens
// with the first frame, so the folder exists only for a session that saw one.
//
// Its first failure (a full disk, a folder it cannot write) stops it and is kept: the
// session and the run go on, and whoever owns it tells the operator.
#include <optional>
#include <string>

#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/recorder.hpp"

namespace imp::pipeline {

class RawRecording {
 public:
  explicit RawRecording(std::string dir) : dir_(std::move(dir)) {}

  // The frame's inputs, then the frame itself when it has both eyes (a replay needs both).
  // False when this call stopped the recording (failure() says why).
  bool add(const CameraFrame& in);
  const std::optional<std::string>& failure() const { return failure_; }
  std::uint64_t frames() const { return frames_; }
  const std::string& dir() const { return dir_; }

 private:
  bool stop(const Error& error);

  std::string dir_;
  std::optional<Recorder> recorder_;
  std::optional<std::string> failure_;
  std::uint64_t frames_ = 0;
};

}  // namespace imp::pipeline
