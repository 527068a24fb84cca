#include "runtime/pipeline/frame_source.hpp"

namespace imp::pipeline {

Result<std::optional<FrameLease>> FrameSource::take(Result<FrameLease> lease) {
  if (!lease && lease.error().code == ErrorCode::NotFound && options_.endAtRecordingEnd) return std::nullopt;
  if (!lease) return std::unexpected(lease.error());
  if (options_.needTruth && (*lease)->truth == nullptr)
    return fail(ErrorCode::InvalidArgument,
                options_.tool + " scores against the simulator's truth: the camera must be sim");
  ++pulled_;
  return std::optional<FrameLease>(std::move(*lease));
}

Result<std::optional<FrameLease>> FrameSource::next() {
  if (options_.frames != 0 && pulled_ >= options_.frames) return std::nullopt;
  return take(camera_.acquire(options_.timeoutNs));
}

Result<std::optional<FrameLease>> FrameSource::nextWithin(TimestampNs timeoutNs) {
  auto lease = camera_.acquire(timeoutNs);
  if (!lease && (lease.error().code == ErrorCode::Timeout || lease.error().code == ErrorCode::Disconnected))
    return std::nullopt;
  return take(std::move(lease));
}

Result<std::uint64_t> FrameSource::run(const FrameHook& hook) {
  for (;;) {
    const std::uint64_t index = pulled_;
    auto frame = next();
    if (!frame) return std::unexpected(frame.error());
    if (!*frame) break;
    auto action = hook(index, ***frame);
    if (!action) return std::unexpected(action.error());
    if (*action == FrameAction::Stop) break;
  }
  return pulled_;
}

Result<std::uint64_t> pullFrames(StereoCamera& camera, const FrameSourceOptions& options, const FrameHook& hook) {
  return FrameSource(camera, options).run(hook);
}

}  // namespace imp::pipeline
