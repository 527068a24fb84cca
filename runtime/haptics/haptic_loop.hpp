#pragma once
// The haptic half of a run (dissertation ch. 6) beside the frame loop: the servo loop,
// the physics loop and the watchdog, each in its own thread, on one device and one
// scene. The frame loop reads the latest HapticFrame every frame and never waits.
//
//   HapticDevice <-> servo (>= 1 kHz) <-> physics (Bullet, >= 500 Hz) -> HapticFrame slot
#include <atomic>
#include <functional>
#include <memory>
#include <thread>

#include "runtime/core/log.hpp"
#include "runtime/haptics/haptic_stats.hpp"
#include "runtime/haptics/haptics_config.hpp"
#include "runtime/haptics/physics_loop.hpp"
#include "runtime/haptics/servo_loop.hpp"
#include "runtime/haptics/tick_clock.hpp"
#include "runtime/haptics/watchdog.hpp"

namespace imp::haptics {

// Tests and the bench: called in the servo tick after the device read, and after each
// physics step (e.g. to make one stall). Set before start().
struct LoopSeams {
  std::function<void(std::uint64_t tick)> servoAfterRead;
  std::function<void(std::uint64_t step)> physicsAfterStep;
};

class HapticLoop {
 public:
  static Result<std::unique_ptr<HapticLoop>> create(HapticDevice& device, HapticsConfig config,
                                                    std::shared_ptr<TimeSource> time, LoopSeams seams = {});
  ~HapticLoop();
  HapticLoop(const HapticLoop&) = delete;
  HapticLoop& operator=(const HapticLoop&) = delete;

  // The device must be running. Real-time scheduling is asked for here; a refusal is
  // one warning and the loops run best effort.
  Status start();
  // Joins the threads and leaves the device without force. Idempotent.
  void stop();
  bool running() const { return running_; }

  // From the frame loop's thread only: the newest frame (valid == false before the first).
  const HapticFrame& latest();
  // Logs what the loops counted since the last call (device errors, stalls): the servo
  // tick itself never logs. From the frame loop's thread.
  void reportNews();
  // Counters at any time; the period and step distributions once stopped.
  HapticStats stats() const;

  const HapticsConfig& config() const { return config_; }
  double servoHz() const { return servoHz_; }
  bool simulatedTime() const { return time_->simulated(); }

 private:
  HapticLoop(HapticDevice& device, HapticsConfig config, std::shared_ptr<TimeSource> time);
  void askForRealtime();

  HapticDevice& device_;
  HapticsConfig config_;
  std::shared_ptr<TimeSource> time_;
  double servoHz_ = 1000;
  LoopChannels channels_;
  std::unique_ptr<ServoLoop> servo_;
  std::unique_ptr<PhysicsLoop> physics_;
  std::unique_ptr<Watchdog> watchdog_;
  std::unique_ptr<TickClock> servoClock_, physicsClock_;
  std::thread servoThread_, physicsThread_, watchdogThread_;
  std::atomic<bool> stop_{false}, watchdogStop_{false};
  bool running_ = false, started_ = false;
  RealtimeReport realtime_;
  std::shared_ptr<spdlog::logger> log_ = log::get("haptics");
  std::uint64_t reportedErrors_ = 0, reportedStalls_ = 0;
};

}  // namespace imp::haptics
