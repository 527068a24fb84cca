#pragma once
// The frames a tool reads beside the frame loop - a benchmark that scores the stages one
// by one, the colour calibration's preview, the scene capture, the haptic calibration's
// HMD view - pulled from the rig's camera as the frame loop pulls them: one acquire per
// frame with a deadline, the end of a recording (NotFound) as the end of the frames, and
// the tool's work as a hook that sees each frame while its buffer is lent. One place for
// the rules every tool needs, instead of a loop of its own in each.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "hal/stereo_camera.hpp"

namespace imp::pipeline {

struct FrameSourceOptions {
  std::uint64_t frames = 0;                // 0: until the hook stops (or the recording ends)
  TimestampNs timeoutNs = 1'000'000'000;   // one acquire's wait
  bool endAtRecordingEnd = true;           // NotFound (a replay ran out) ends the frames, not an error
  // A frame without the simulator's truth is an error naming `tool`: for the benchmarks
  // that score against it (scoring only: no stage reads it).
  bool needTruth = false;
  std::string tool = "imp";
};

enum class FrameAction { Next, Stop };
// `index` counts the frames handed to the hook, from 0.
using FrameHook = std::function<Result<FrameAction>(std::uint64_t index, const StereoFrame& frame)>;

class FrameSource {
 public:
  FrameSource(StereoCamera& camera, FrameSourceOptions options) : camera_(camera), options_(std::move(options)) {}

  // The next frame, or nullopt at the end (the asked-for count reached, or the
  // recording's end). Errors: the camera's, or a frame without truth when it is needed.
  Result<std::optional<FrameLease>> next();
  // The next frame if one comes within `timeoutNs`; nullopt when none did because the
  // camera timed out or is away for now (it may come back: a tool that also reads
  // another device looks again later). Other errors as next().
  Result<std::optional<FrameLease>> nextWithin(TimestampNs timeoutNs);

  // Every frame through `hook` until the count, the recording's end or the hook's Stop;
  // the frames handed to it.
  Result<std::uint64_t> run(const FrameHook& hook);

  std::uint64_t pulled() const { return pulled_; }
  StereoCamera& camera() { return camera_; }

 private:
  Result<std::optional<FrameLease>> take(Result<FrameLease> lease);

  StereoCamera& camera_;
  FrameSourceOptions options_;
  std::uint64_t pulled_ = 0;
};

// FrameSource(camera, options).run(hook).
Result<std::uint64_t> pullFrames(StereoCamera& camera, const FrameSourceOptions& options, const FrameHook& hook);

}  // namespace imp::pipeline
