#pragma once
// The frame loop: one stereo frame at a time - acquire, read the glove switch and
// knob, detect tags in both eyes, track the board, the hand, the model's state,
// composite, record, present - timing every stage on the monotonic clock against the
// frame's deadline, degrading stages that would overrun. It owns the order and the
// deadline; the stages own no devices, and nothing here waits on the behaviour model.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/presented_frame.hpp"
#include "runtime/core/product/product_model.hpp"
#include "runtime/haptics/haptic_loop.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/rig.hpp"
#include "runtime/pipeline/run_stats.hpp"
#include "runtime/render/render_config.hpp"
#include "runtime/tracking/stereo_tracker.hpp"
#include "runtime/tracking/tracking_config.hpp"
#include "runtime/vhmr/vhmr_settings.hpp"

namespace imp::pipeline {

// How long and how fast.
struct RunLimits {
  std::uint64_t frames = 0;              // 0 = until the camera ends
  int maxConsecutiveCameraErrors = 300;  // then the run fails (the camera is gone)
  double budgetMs = 0;                   // the CPU stages' budget per frame; 0 = the camera's frame interval
  bool degrade = true;  // degrade stages that would overrun (DegradePolicy) rather than be late
};

// Which stages run, and how. Tracking runs when the product model has a board; hand
// interaction when it has a prototype and `hand` is set; the compositor when `render`
// is enabled, there is a prototype and the rig has a GPU surface, else the CPU overlay.
struct StageSettings {
  tracking::TrackingConfig tracking;
  std::optional<interaction::HandSettings> hand;
  // The glove's key colour (`vision.segmentation`): the hand stage's, and mask H's for the
  // camouflage where no hand stage runs (a desk with no prototype to point at).
  vision::KeyColorParams handKey;
  render::RenderConfig render;
  // False: no picture at all (neither compositor nor overlay); the display gets empty
  // frames. For benchmarks of the CPU stages alone, with the null display.
  bool drawFrames = true;
  std::string recordDir;  // empty = no recording
  // The scale of the eyes read back from a display's own surface for onPresentedFrame
  // (`video.scale`), in (0, 1].
  double presentedFrameScale = 1.0;
  // The haptic device erased (issue 14): needs the compositor and a tracked board; the
  // compositor then runs without a prototype too.
  std::optional<vhmr::VhmrSettings> vhmr;
};

// A frame as a study session sees it (LoopHooks::onEvents): its user events and the
// model's latest state, valid only during the call.
struct FrameEvents {
  std::uint64_t index = 0;  // frames done before this one
  double timeS = 0;         // camera clock since the first frame
  std::span<const interaction::InteractionEvent> events;
  const behavior::StateSnapshot* state = nullptr;  // null: no model, or no step yet
  const tracking::TrackingResult* pose = nullptr;  // null: nothing tracked (no board)
  std::uint64_t droppedTotal = 0;
};

// A camera frame as acquired, with the glove's and the knob's events read in it and the
// calibration it was taken with (LoopHooks::onCameraFrame): what a Recorder writes, valid
// only during the call.
struct CameraFrame {
  const StereoFrame& frame;
  std::span<const SwitchEvent> presses;
  std::span<const EncoderEvent> turns;
  const StereoCalibration& calibration;
};

// What the caller hears of a run, and when it may end it.
struct LoopHooks {
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  // Checked before every frame: false ends the run (the daemon's stop and reload).
  std::function<bool()> keepGoing;
  // After every frame, with the stats so far and the tracking result (or null).
  std::function<void(const RunStats&, const tracking::TrackingResult*)> onFrame;
  // After each present, with the frame shown (views valid only during the call), its
  // index and its time on the camera's clock since the first frame.
  std::function<void(const CompositedFrame&, std::uint64_t index, double timeS)> onPresented;
  // Each presented frame's pixels (runtime/core/presented_frame.hpp), for the session video
  // and the console's live view (console::FrameSlotLiveView): on a display with its own GPU surface
  // they come from the compositor's asynchronous read-back, a frame or two late. Set, it
  // turns that read-back on; the call must not block (consumers copy and drop).
  std::function<void(const PresentedFrame&)> onPresentedFrame;
  // After the model stage of every frame, on the loop's thread - the model's event queue's
  // one producer - so it may send the model events of its own (a study task's reset).
  std::function<void(const FrameEvents&)> onEvents;
  // Every camera frame, after onEvents and before the present, on the loop's thread: a
  // study session records its raw/ folder from here, so that it starts and stops with the
  // session while the loop runs on (stages.recordDir records the whole run instead). Its
  // time counts as the frame's record stage.
  std::function<void(const CameraFrame&)> onCameraFrame;
  // Tests: called as each stage starts ("detect", "hand", ...), e.g. to make one slow.
  std::function<void(const char* stage)> stageHook;
};

struct LoopOptions {
  RunLimits limits;
  StageSettings stages;
  LoopHooks hooks;
  // The product on the desk (board to track, prototype to point at and draw).
  std::shared_ptr<const product::ProductModel> product;
  // The product's behaviour model, running beside the loop; null = none. Presses and
  // knob turns go to it, its latest state is read every frame, never waited on.
  std::shared_ptr<behavior::Behavior> behavior;
  // The haptic loop (servo + physics) beside the frame loop; null = none. Started with
  // the devices, stopped before them; its latest HapticFrame is read every frame.
  std::shared_ptr<haptics::HapticLoop> haptics;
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
