#pragma once
// The frame loop of the foundation: one stereo frame at a time - acquire, read the
// glove switch and knob, detect tags in both eyes, draw what was seen, record,
// present - timing every stage on the monotonic clock. It owns the order; the
// stages own no devices.
#include <functional>
#include <memory>
#include <string>

#include "runtime/interaction/hand_stage.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/pipeline/run_stats.hpp"
#include "runtime/tracking/apriltag_detector.hpp"

namespace imp::pipeline {

struct LoopOptions {
  std::uint64_t frames = 0;            // 0 = until the camera ends
  std::string recordDir;               // empty = no recording
  tracking::DetectorSettings detector;
  int maxConsecutiveCameraErrors = 300;  // then the run fails (the camera is gone)
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  // Hand interaction (issue 4), on when all three are set: segmentation and
  // fingertip per eye, ray casting, glove switch and knob events. Owned by the caller.
  const interaction::PrototypeModel* prototype = nullptr;
  const interaction::HandSettings* hand = nullptr;
  interaction::PoseSource* poses = nullptr;
};

class FrameLoop {
 public:
  FrameLoop(Rig& rig, LoopOptions options) : rig_(rig), options_(std::move(options)) {}
  // Runs to completion; returns the stats or the error that ended the run.
  Result<RunStats> run();

 private:
  Rig& rig_;
  LoopOptions options_;
};

}  // namespace imp::pipeline
