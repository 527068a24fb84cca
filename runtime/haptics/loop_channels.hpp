#pragma once
// What the haptic loop's threads share, none of it behind a lock: latest-value slots
// (servo -> physics: the handle and the impulse given to the user; physics -> servo:
// the tool; servo -> frame loop: the HapticFrame), each loop's heartbeat for the
// watchdog, and the watchdog's verdict.
#include <atomic>
#include <cstdint>

#include "runtime/core/triple_buffer.hpp"
#include "runtime/haptics/haptic_frame.hpp"
#include "runtime/haptics/physics_world.hpp"

namespace imp::haptics {

struct HandleSample {
  bool valid = false;
  TimestampNs timestamp = 0;
  Eigen::Isometry3d T_board_handle = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // board frame
  // The impulse the device has given the user since the start (N s, board frame): the
  // physics gives the tool its opposite, step by step, whatever the two loops' rates.
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
};

struct ToolSample {
  bool valid = false;
  TimestampNs timestamp = 0;  // the step it came from, on the physics loop's clock
  BodyState tool;
  int objectCount = 0;
  std::array<Eigen::Isometry3d, kMaxVirtualObjects> objects = identityPoses();
};

// One writer (its loop); the watchdog reads. A tick is running while begun != ended.
struct Heartbeat {
  std::atomic<std::uint64_t> begun{0}, ended{0};
  std::atomic<TimestampNs> lastBegin{0};
  void begin(TimestampNs now) {
    lastBegin.store(now, std::memory_order_relaxed);
    begun.fetch_add(1, std::memory_order_release);
  }
  void end() { ended.fetch_add(1, std::memory_order_release); }
};

struct SafetyState {
  std::atomic<bool> stalled{false};       // a loop is stalled now: no force
  std::atomic<std::uint64_t> trips{0};    // stalls seen; the servo ramps up again after each
  std::atomic<std::uint64_t> servoStalls{0}, physicsStalls{0};
  // When the watchdog last zeroed the force (its clock, stored before `trips` counts the
  // trip): the force the servo last commanded acted on the user until then, not until the
  // servo's next tick - the impulse the tool gets back ends there too.
  std::atomic<TimestampNs> zeroedAt{0};
};

struct LoopChannels {
  TripleBuffer<HandleSample> handles;
  TripleBuffer<ToolSample> tools;
  TripleBuffer<HapticFrame> frames;
  Heartbeat servoBeat, physicsBeat;
  SafetyState safety;

  // Every slot back to "nothing yet" (the loop's start, a test's).
  void resetSlots() {
    handles.reset(HandleSample{});
    tools.reset(ToolSample{});
    frames.reset(HapticFrame{});
  }
};

}  // namespace imp::haptics
