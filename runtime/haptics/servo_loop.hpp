#pragma once
// The servo loop (>= 1 kHz, its own thread): each tick reads the device, renders the
// virtual coupling from the latest tool state, scaled by the ramp, and commands it
// through the device's clamp (the only path a force takes; whether what reached the motors
// kept to their rating is the device's own count, HapticDevice::forceAudit). It then hands the handle
// and the impulse given to the user to the physics, and the HapticFrame to the frame
// loop. Nothing in a tick allocates, locks or logs: counters are atomics and the
// caller logs them from its own thread.
#include <atomic>
#include <functional>

#include "hal/haptic_device.hpp"
#include "runtime/haptics/coupling.hpp"
#include "runtime/haptics/force_ramp.hpp"
#include "runtime/haptics/loop_channels.hpp"
#include "runtime/haptics/sample_ring.hpp"
#include "runtime/haptics/tick_clock.hpp"

namespace imp::haptics {

struct ServoSettings {
  double hz = 1000;
  CouplingGains gains;
  double rampS = 0.5;
  Eigen::Isometry3d T_board_base = Eigen::Isometry3d::Identity();
  // The tool is stale (physics stalled) when its last step began longer ago than this.
  TimestampNs toolStaleNs = 1'750'000;
  // A tool state is extrapolated by its velocity at most this far (two physics steps).
  TimestampNs maxExtrapolationNs = 2'000'000;
  std::size_t historySamples = 120'000;
};

struct ServoCounters {
  std::atomic<std::uint64_t> ticks{0};
  std::atomic<std::uint64_t> saturatedTicks{0};        // asked for more than the limit: clamped
  std::atomic<std::uint64_t> readErrors{0}, commandErrors{0};
  std::atomic<int> lastErrorCode{0};  // ErrorCode of the last device error
};

class ServoLoop {
 public:
  // `afterRead`: a seam for tests and the bench (e.g. a tick that stalls); set before start.
  ServoLoop(HapticDevice& device, const ServoSettings& settings, LoopChannels& channels,
            std::function<void(std::uint64_t tick)> afterRead = {});

  TimestampNs periodNs() const { return periodNs_; }
  // One tick at `now` (this loop's clock); public so tests can step it by hand.
  void tick(TimestampNs now);
  // The thread's body: ticks at the period on absolute deadlines until `stop` (or the
  // clock's shutdown), then leaves the device without force.
  void run(TickClock& clock, const std::atomic<bool>& stop);

  const ServoCounters& counters() const { return counters_; }
  const SampleRing& periodsUs() const { return periods_; }  // read after the thread ended
  // Per tick of run(): how long after its deadline the thread woke, and how long the tick
  // took - which of the two a long period came from (the scheduler, or the tick's work).
  const SampleRing& wakeLateUs() const { return wakeLate_; }
  const SampleRing& tickUs() const { return work_; }

 private:
  Eigen::Vector3d couplingOnHandle(TimestampNs now, const HapticState& state, const ToolSample& tool);
  void publish(TimestampNs now, const HapticState& state, const ToolSample& tool, const Eigen::Vector3d& applied);

  HapticDevice& device_;
  ServoSettings s_;
  LoopChannels& ch_;
  std::function<void(std::uint64_t)> afterRead_;
  TimestampNs periodNs_;
  ForceRamp ramp_;
  ServoCounters counters_;
  SampleRing periods_, wakeLate_, work_;
  TimestampNs lastTick_ = -1, lastCommand_ = -1;
  Eigen::Vector3d lastAppliedBase_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d impulseBoard_ = Eigen::Vector3d::Zero();
  std::uint64_t tripsSeen_ = 0;
  bool forceOn_ = false;
  Eigen::Vector3d toolPosition_ = Eigen::Vector3d::Zero();  // as the coupling used it (board)
};

}  // namespace imp::haptics
