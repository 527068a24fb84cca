#include "sim_devices/sim_arm.hpp"

#include <algorithm>

#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

using G = SimHapticGeometry;
constexpr const char* kArmKey = "sim.haptic_arm";

double ratingOf(const SimHapticConfig& c) { return c.ratedForceN > 0 ? c.ratedForceN : c.limits.maxForceN; }
// Beyond the rating by more than rounding: a clamp to the rating itself is not a violation.
// A force that is not finite is beyond any rating.
bool overRating(const Eigen::Vector3d& f, double ratingN) { return !f.allFinite() || f.norm() > ratingN * (1 + 1e-9); }

}  // namespace

SimArm::SimArm(SimHapticConfig config)
    : config_(std::move(config)), position_(handTarget(0)), history_(kHistorySteps, position_) {
  audit_.ratingN = ratingOf(config_);
}

Status SimArm::adopt(SimHapticConfig config) {
  std::lock_guard lock(mutex_);
  if (stepped_)
    return fail(ErrorCode::InvalidState,
                "the simulated haptic arm has already moved; its device must be opened before the rig starts");
  config_ = std::move(config);
  position_ = handTarget(0);
  velocity_.setZero();
  commanded_.setZero();
  audit_ = ForceAudit{};
  audit_.ratingN = ratingOf(config_);
  std::fill(history_.begin(), history_.end(), position_);
  return {};
}

Eigen::Vector3d SimArm::handTarget(double t) const {
  const auto& targets = config_.handTargets;
  if (targets.empty()) return G::nominalCentre();
  if (t <= targets.front().t) return targets.front().position;
  for (std::size_t i = 1; i < targets.size(); ++i) {
    if (t >= targets[i].t) continue;
    const double span = targets[i].t - targets[i - 1].t;
    const double a = (t - targets[i - 1].t) / span;
    return (1 - a) * targets[i - 1].position + a * targets[i].position;
  }
  return targets.back().position;
}

Eigen::Vector3d SimArm::handTargetVelocity(double t) const {
  const auto& targets = config_.handTargets;
  for (std::size_t i = 1; i < targets.size(); ++i)
    if (t >= targets[i - 1].t && t < targets[i].t)
      return (targets[i].position - targets[i - 1].position) / (targets[i].t - targets[i - 1].t);
  return Eigen::Vector3d::Zero();
}

std::uint32_t SimArm::buttonsAt(double t) const {
  std::uint32_t bits = 0;
  for (const auto& press : config_.buttonPresses)
    if (t >= press.at && t < press.at + press.hold) bits |= 1u << press.button;
  return bits;
}

void SimArm::step(TimestampNs t) {
  // An unplugged device drops its command; the application must command again.
  if (config_.disconnect.contains(t)) commanded_.setZero();
  if (overRating(commanded_, audit_.ratingN)) ++audit_.stepsOverRating;
  const double ts = nsToSeconds(t);
  const double dt = nsToSeconds(kStepNs);
  const Eigen::Vector3d force = commanded_ + config_.handStiffness * (handTarget(ts) - position_) +
                                config_.handDamping * (handTargetVelocity(ts) - velocity_) -
                                config_.dampingNsPerM * velocity_;
  velocity_ += force / config_.massKg * dt;
  position_ += velocity_ * dt;
  // Mechanical stops keep the tip where the arm can reach (and IK stays exact).
  const Eigen::Vector3d lo = config_.limits.workspaceMin.array() - G::kStopMargin;
  const Eigen::Vector3d hi = config_.limits.workspaceMax.array() + G::kStopMargin;
  for (int i = 0; i < 3; ++i) {
    if (position_[i] < lo[i]) position_[i] = lo[i], velocity_[i] = std::max(velocity_[i], 0.0);
    if (position_[i] > hi[i]) position_[i] = hi[i], velocity_[i] = std::min(velocity_[i], 0.0);
  }
  simNs_ = t;
  stepped_ = true;
  history_[static_cast<std::size_t>(t / kStepNs) % kHistorySteps] = position_;
}

void SimArm::stepTo(TimestampNs nowNs) {
  while (simNs_ + kStepNs <= nowNs) step(simNs_ + kStepNs);
}

SimArm::Snapshot SimArm::advance(TimestampNs nowNs) {
  std::lock_guard lock(mutex_);
  stepTo(nowNs);
  return {simNs_, position_, velocity_, commanded_};
}

void SimArm::command(TimestampNs nowNs, const Eigen::Vector3d& force) {
  std::lock_guard lock(mutex_);
  stepTo(nowNs);  // the old force acted until now
  commanded_ = force;
  ++audit_.commands;
  if (overRating(force, audit_.ratingN)) ++audit_.overRating;
  if (force.allFinite()) audit_.maxN = std::max(audit_.maxN, force.norm());
}

void SimArm::clearCommand() {  // the amplifiers off: a zero force, told like any other
  std::lock_guard lock(mutex_);
  commanded_.setZero();
  ++audit_.commands;
}

ForceAudit SimArm::forceAudit() {
  std::lock_guard lock(mutex_);
  return audit_;
}

std::array<double, kMaxHapticJoints> SimArm::jointsAt(TimestampNs tNs) {
  std::lock_guard lock(mutex_);
  stepTo(tNs);
  const TimestampNs last = simNs_ / kStepNs;
  const TimestampNs wanted = std::max<TimestampNs>(0, tNs) / kStepNs;
  const TimestampNs kept = static_cast<TimestampNs>(kHistorySteps) - 1;
  const TimestampNs k = std::clamp(wanted, std::max<TimestampNs>(0, last - kept), last);
  return G::inverseKinematics(history_[static_cast<std::size_t>(k) % kHistorySteps]);
}

Result<std::shared_ptr<SimArm>> sharedArm(const DeviceRequest& request, const SimHapticConfig& config) {
  bool made = false;
  auto arm = request.context.shared<SimArm>(kArmKey, [&]() -> Result<std::shared_ptr<SimArm>> {
    made = true;
    return std::make_shared<SimArm>(config);
  });
  if (!arm || made) return arm;
  if (auto s = (*arm)->adopt(config); !s) return std::unexpected(s.error());
  return arm;
}

Result<std::shared_ptr<SimArm>> sharedArm(const DeviceRequest& request) {
  return request.context.shared<SimArm>(kArmKey, [&]() -> Result<std::shared_ptr<SimArm>> {
    const ParamNode noDeviceParams = ParamNode::map("", 0, "");
    auto config = parseSimHapticConfig(noDeviceParams, scenarioSection(request, "haptic"));
    if (!config) return std::unexpected(config.error());
    return std::make_shared<SimArm>(std::move(*config));
  });
}

}  // namespace imp::sim
