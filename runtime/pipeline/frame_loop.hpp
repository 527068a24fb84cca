#pragma once
// The frame loop: one stereo frame at a time - acquire, read the glove switch and
// knob, detect tags in both eyes, track the board, the hand, the model's state,
// composite, record, present - timing every stage on the monotonic clock against the
// frame's deadline, degrading stages that would overrun. It owns the order and the
// deadline; the stages own no devices, and nothing here waits on the behaviour model.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "hal/gpu_surface.hpp"
#include "runtime/behavior/behavior.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/pipeline/degrade_policy.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/render/render_config.hpp"
#include "runtime/pipeline/run_stats.hpp"
#include "runtime/tracking/apriltag_detector.hpp"
#include "runtime/tracking/board.hpp"
#include "runtime/tracking/stereo_tracker.hpp"
#include "runtime/tracking/tracking_config.hpp"

namespace imp::pipeline {

struct LoopOptions {
  std::uint64_t frames = 0;            // 0 = until the camera ends
  std::string recordDir;               // empty = no recording
  tracking::TrackingConfig tracking;   // detector, ROI, LM and pose-filter settings
  std::optional<tracking::Board> board;  // tracked when given (Fig. 3.1 stereo/mono switch)
  int maxConsecutiveCameraErrors = 300;  // then the run fails (the camera is gone)
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  // Checked before every frame: false ends the run (the daemon's stop and reload).
  std::function<bool()> keepGoing;
  // After every frame, with the stats so far and the tracking result (or null).
  std::function<void(const RunStats&, const tracking::TrackingResult*)> onFrame;
  // Hand interaction (issue 4), on when prototype and hand are set and a pose source
  // exists (given, or the tracker's): segmentation and
  // fingertip per eye, ray casting, glove switch and knob events. Owned by the caller.
  const interaction::PrototypeModel* prototype = nullptr;
  const interaction::HandSettings* hand = nullptr;
  interaction::PoseSource* poses = nullptr;  // null: the marker tracker's pose (needs `board`)
  // The product's behaviour model (owned by the caller): presses and knob turns go to
  // it, its latest state is read every frame. Never waited on.
  behavior::Behavior* behavior = nullptr;
  // Compositing (issue 6): with `render` set and enabled, frames are composited with
  // OpenGL ES on the display's own GPU surface, else on `gpu` (a headless context the
  // caller made and released from its thread); without either, the CPU overlay.
  const render::RenderConfig* render = nullptr;
  GpuSurface* gpu = nullptr;
  // False: no picture at all (neither compositor nor overlay); the display gets empty
  // frames. For benchmarks of the CPU stages alone, with the null display.
  bool drawFrames = true;
  // The CPU stages' budget per frame; 0 = the camera's frame interval.
  double budgetMs = 0;
  bool degrade = true;  // degrade stages that would overrun (DegradePolicy) rather than be late
  // After each present, with the frame shown (views valid only during the call) and its
  // index: `imp run` keeps a few for its contact sheet.
  std::function<void(const CompositedFrame&, std::uint64_t index, double timeS)> onPresented;
  // Tests: called as each stage starts ("detect", "hand", ...), e.g. to make one slow.
  std::function<void(const char* stage)> stageHook;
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
