#include "runtime/haptics/physics_loop.hpp"

#include <algorithm>

namespace imp::haptics {

PhysicsLoop::PhysicsLoop(std::unique_ptr<PhysicsWorld> world, double hz, const CouplingGains& gains,
                         LoopChannels& channels, std::size_t historySamples, std::function<void(std::uint64_t)> afterStep)
    : world_(std::move(world)),
      periodNs_(static_cast<TimestampNs>(1e9 / hz + 0.5)),
      dt_(nsToSeconds(periodNs_)),
      gains_(gains),
      ch_(channels),
      afterStep_(std::move(afterStep)),
      stepMs_(historySamples) {}

void PhysicsLoop::step(TimestampNs now) {
  ch_.physicsBeat.begin(now);
  ch_.handles.refresh();
  const HandleSample& handle = ch_.handles.front();
  if (!handle.valid) {  // the servo has not read the device yet: nothing to hold the tool
    ch_.physicsBeat.end();
    return;
  }
  if (!placed_) {  // the tool starts in the user's hand
    world_->placeTool(handle.T_board_handle);
    impulseUsed_ = handle.impulse;
    placed_ = true;
  }
  const TimestampNs t0 = monotonicNowNs();
  const Eigen::Vector3d force = -(handle.impulse - impulseUsed_) / dt_;
  impulseUsed_ = handle.impulse;
  const BodyState before = world_->tool();
  const Eigen::Vector3d torque = orientationTorque(gains_, handle.T_board_handle.linear(), before.pose.linear(),
                                                   before.angularVelocity, world_->toolInertiaWorld());
  world_->step(dt_, force, torque);
  const PhysicsWorld::Penetration reached = world_->toolPenetration();
  const double penetration = reached.intoRealM;
  stepMs_.push(static_cast<float>(nsToSeconds(monotonicNowNs() - t0) * 1e3));

  ToolSample& out = ch_.tools.back();
  out.valid = true;
  out.timestamp = now;
  out.tool = world_->tool();
  out.objectCount = std::min(world_->objectCount(), kMaxVirtualObjects);
  for (int i = 0; i < out.objectCount; ++i) out.objects[static_cast<std::size_t>(i)] = world_->objectPose(i);
  ch_.tools.publish();

  counters_.penetrationM.store(penetration, std::memory_order_relaxed);
  if (penetration > counters_.maxPenetrationM.load(std::memory_order_relaxed))
    counters_.maxPenetrationM.store(penetration, std::memory_order_relaxed);
  if (reached.intoObjectsM > counters_.maxObjectPenetrationM.load(std::memory_order_relaxed))
    counters_.maxObjectPenetrationM.store(reached.intoObjectsM, std::memory_order_relaxed);
  if (counters_.firstStep.load(std::memory_order_relaxed) < 0) counters_.firstStep.store(now, std::memory_order_relaxed);
  counters_.lastStep.store(now, std::memory_order_relaxed);
  const std::uint64_t n = counters_.steps.fetch_add(1, std::memory_order_relaxed) + 1;
  if (afterStep_) afterStep_(n);
  ch_.physicsBeat.end();
}

void PhysicsLoop::run(TickClock& clock, const std::atomic<bool>& stop) {
  TimestampNs next = clock.now();
  while (!stop.load(std::memory_order_relaxed)) {
    if (!clock.sleepUntil(next)) break;
    const TimestampNs now = clock.now();
    step(now);
    next += periodNs_;
    if (next <= now) next += ((now - next) / periodNs_ + 1) * periodNs_;
  }
}

}  // namespace imp::haptics
