#pragma once
// The physics loop (>= 500 Hz, its own thread): each step takes the latest handle from
// the servo, gives the tool the opposite of the impulse the device gave the user since
// the last step plus the torque that turns it towards the stylus, steps the world by
// one fixed dt and publishes the tool (and the virtual objects) for the servo.
#include <atomic>
#include <functional>
#include <memory>

#include "runtime/haptics/coupling.hpp"
#include "runtime/haptics/loop_channels.hpp"
#include "runtime/haptics/physics_world.hpp"
#include "runtime/haptics/sample_ring.hpp"
#include "runtime/haptics/tick_clock.hpp"

namespace imp::haptics {

struct PhysicsCounters {
  std::atomic<std::uint64_t> steps{0};
  std::atomic<TimestampNs> firstStep{-1}, lastStep{-1};  // this loop's clock
  std::atomic<double> maxPenetrationM{0};  // into the counterparts of real objects
  std::atomic<double> penetrationM{0};     // the same, after the last step
  std::atomic<double> maxObjectPenetrationM{0};  // into the dynamic virtual objects
};

class PhysicsLoop {
 public:
  // `afterStep`: a seam for tests and the bench (e.g. a step that stalls); set before start.
  PhysicsLoop(std::unique_ptr<PhysicsWorld> world, double hz, const CouplingGains& gains, LoopChannels& channels,
              std::size_t historySamples, std::function<void(std::uint64_t step)> afterStep = {});

  TimestampNs periodNs() const { return periodNs_; }
  // One step at `now` (this loop's clock); nothing happens before the first handle.
  void step(TimestampNs now);
  void run(TickClock& clock, const std::atomic<bool>& stop);

  const PhysicsCounters& counters() const { return counters_; }
  const SampleRing& stepMs() const { return stepMs_; }  // read after the thread ended
  PhysicsWorld& world() { return *world_; }

 private:
  std::unique_ptr<PhysicsWorld> world_;
  TimestampNs periodNs_;
  double dt_;
  CouplingGains gains_;
  LoopChannels& ch_;
  std::function<void(std::uint64_t)> afterStep_;
  PhysicsCounters counters_;
  SampleRing stepMs_;
  bool placed_ = false;
  Eigen::Vector3d impulseUsed_ = Eigen::Vector3d::Zero();
};

}  // namespace imp::haptics
