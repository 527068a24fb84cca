#pragma once
// One run of the frame loop: the stages, built once, and the per-frame sequence of
// their process() calls with the timing and the degrade policy around them. Each
// step is a short method, so that run() reads as the order of the frame.
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "runtime/core/log.hpp"
#include "runtime/interaction/hand_stage.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/pipeline/degrade_policy.hpp"
#include "runtime/pipeline/frame_loop.hpp"
#include "runtime/pipeline/haptic_bodies.hpp"
#include "runtime/pipeline/overlay.hpp"
#include "runtime/pipeline/recorder.hpp"
#include "runtime/pipeline/stage_timer.hpp"
#include "runtime/pipeline/state_stage.hpp"
#include "runtime/pipeline/tracked_pose_source.hpp"
#include "runtime/pipeline/vhmr_stage.hpp"
#include "runtime/render/compositor.hpp"
#include "runtime/tracking/detect_stage.hpp"
#include "runtime/tracking/pose_stage.hpp"

namespace imp::pipeline {

// The stages of one run; those the config does not ask for stay empty.
struct LoopStages {
  std::optional<tracking::DetectStage> detect;
  std::optional<tracking::PoseStage> pose;
  std::optional<TrackedPoseSource> poses;  // the hand stage's view of the tracked pose
  std::optional<interaction::HandStage> hand;
  std::optional<interaction::Interaction> events;
  std::optional<StateStage> state;
  std::optional<OverlayStage> overlay;
  std::unique_ptr<render::Compositor> compositor;
  std::optional<HapticBodies> bodies;  // the haptic loop's tool and objects, when both run
  std::unique_ptr<VhmrStage> vhmr;  // after the compositor: it draws with the compositor's context
};

// What this frame's stages produced; null where a stage did not run.
struct FrameResults {
  std::vector<SwitchEvent> switchEvents;
  std::vector<EncoderEvent> encoderEvents;
  std::optional<tracking::DetectOutput> detect;  // none: detection skipped this frame
  std::optional<tracking::PoseOutput> pose;      // the last pose (held while detection is skipped)
  const interaction::HandOutput* hand = nullptr;
  StateOutput state;
  std::span<const interaction::InteractionEvent> events;  // made this frame
  std::array<ImageView, 2> annotated{};  // the overlay's eyes, when it ran
  double timeS = 0;                      // camera clock since the first frame
  const haptics::HapticFrame* haptic = nullptr;  // the haptic loop's latest, when it runs
};

class LoopRun {
 public:
  LoopRun(Rig& rig, const LoopOptions& options)
      : rig_(rig), o_(options), policy_(0, options.limits.degrade) {}
  Result<RunStats> run();

 private:
  Status setUp();
  Status setUpCompositor();
  Status startHaptics();
  void hook(const char* stage) const {
    if (o_.hooks.stageHook) o_.hooks.stageHook(stage);
  }
  // The frame's steps, in order.
  Status processFrame(const StereoFrame& frame, TimestampNs frameStart);
  void cpuStages(const StereoFrame& frame);
  void input();
  void hapticInput();
  void publishToVhmr(const vhmr::HapticSample& sample);
  void placeBodies(render::SceneState& scene, const tracking::TrackingResult* pose);
  void detect(const StereoFrame& frame, double cpuMs);
  void track(const StereoFrame& frame);
  void hand(const StereoFrame& frame, double cpuMs);
  void interact();
  void modelState();
  Result<CompositedFrame> picture(const StereoFrame& frame);
  Result<CompositedFrame> composite(const StereoFrame& frame);
  bool vhmrScene(render::SceneState& scene);
  Status record(const StereoFrame& frame);
  void stopRecording(const Error& error);
  void handOut(const CompositedFrame& out, const StereoFrame& frame, TimestampNs presented);
  void drainReadback();
  void account(const StereoFrame& frame, TimestampNs frameStart, TimestampNs acquired, TimestampNs presented);
  // After a failed acquire: try again, end the run (a replay ended), or fail it.
  enum class CameraVerdict { Retry, End, Fail };
  CameraVerdict cameraFailed(const Error& error);
  bool more() const;
  void releaseGpu();
  void finish();

  Rig& rig_;
  const LoopOptions& o_;
  const product::Prototype* prototype_ = nullptr;
  std::shared_ptr<spdlog::logger> log_ = log::get("pipeline");
  RunStats stats_;
  StageTimer timer_;
  DegradePolicy policy_;
  LoopStages stages_;
  FrameResults now_;
  std::optional<Recorder> recorder_;
  GpuSurface* surface_ = nullptr;
  bool annotate_ = false;  // the CPU overlay runs (no compositor, or its debug overlay)
  int consecutiveErrors_ = 0;
  TimestampNs runStart_ = 0;
  std::optional<TimestampNs> firstTimestamp_;
  SampleSeries latencyFromAcquireMs_;
  std::uint64_t readbackLost_ = 0;  // read-back drops not yet told to onPresentedFrame
};

}  // namespace imp::pipeline
