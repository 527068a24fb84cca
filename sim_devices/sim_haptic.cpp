#include "sim_devices/sim_haptic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "hal/servo_rate.hpp"
#include "runtime/core/geometry_params.hpp"
#include "sim_devices/sim_arm.hpp"
#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

using G = SimHapticGeometry;

Eigen::Vector3d stylusVector() {  // in the forearm's frame
  return G::kStylusLength *
         Eigen::Vector3d(0, -std::cos(G::kStylusDownRad), -std::sin(G::kStylusDownRad));
}

Result<double> readNonNegative(const ParamNode& node, std::string_view key, double fallback,
                               bool strictlyPositive) {
  auto value = node.getOr<double>(key, fallback);
  if (!value) return value;
  if (*value < 0 || (strictlyPositive && *value == 0))
    return node.find(key)->error(strictlyPositive ? "must be > 0" : "must be >= 0");
  return value;
}

Status parseDeviceParams(const ParamNode& params, SimHapticConfig& config) {
  if (auto s = params.checkKeys(
          {"backend", "required", "max_force_n", "workspace", "servo_hz", "mass_kg", "damping", "faults"});
      !s)
    return s;
  auto force = readNonNegative(params, "max_force_n", 3.3, true);
  if (!force) return std::unexpected(force.error());
  auto servo = readServoHz(params, "servo_hz", 1000);
  if (!servo) return std::unexpected(servo.error());
  auto mass = readNonNegative(params, "mass_kg", config.massKg, true);
  if (!mass) return std::unexpected(mass.error());
  auto damping = readNonNegative(params, "damping", config.dampingNsPerM, false);
  if (!damping) return std::unexpected(damping.error());
  config.limits.maxForceN = *force;
  config.limits.nominalServoHz = *servo;
  config.massKg = *mass;
  config.dampingNsPerM = *damping;
  const Eigen::Vector3d half(0.08, 0.06, 0.035);
  config.limits.workspaceMin = G::nominalCentre() - half;
  config.limits.workspaceMax = G::nominalCentre() + half;
  if (auto s = config::parseBox(params.find("workspace"), config.limits.workspaceMin, config.limits.workspaceMax); !s)
    return s;
  if (const ParamNode* faults = params.find("faults"); faults != nullptr && !faults->isNull()) {
    if (!faults->isMap()) return faults->error("expected a map");
    if (auto s = faults->checkKeys({"disconnect_at", "reconnect_at"}); !s) return s;
    auto window = parseDisconnectWindow(*faults);
    if (!window) return std::unexpected(window.error());
    config.disconnect = *window;
  }
  return {};
}

Status parseTargets(const ParamNode& targets, SimHapticConfig& config) {
  if (!targets.isList()) return targets.error("expected a list of {t, position: [x, y, z]}");
  for (const ParamNode& item : targets.items()) {
    if (!item.isMap()) return item.error("expected a map {t, position}");
    if (auto s = item.checkKeys({"t", "position"}); !s) return s;
    auto t = item.get<double>("t");
    if (!t) return std::unexpected(t.error());
    if (!config.handTargets.empty() && *t < config.handTargets.back().t)
      return item.find("t")->error("targets must be in time order");
    auto position = item.at("position");
    if (!position) return std::unexpected(position.error());
    auto p = (*position)->asNumbers(3);
    if (!p) return std::unexpected(p.error());
    config.handTargets.push_back({*t, Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2])});
  }
  return {};
}

Status parseHand(const ParamNode& hand, SimHapticConfig& config) {
  if (hand.isNull()) return {};
  if (!hand.isMap()) return hand.error("expected a map {stiffness, damping, frame, targets}");
  if (auto s = hand.checkKeys({"stiffness", "damping", "frame", "targets"}); !s) return s;
  auto frame = hand.getOr<std::string>("frame", "base");
  if (!frame) return std::unexpected(frame.error());
  if (*frame != "base" && *frame != "board") return hand.find("frame")->error("must be base or board");
  config.handInBoardFrame = *frame == "board";
  auto k = readNonNegative(hand, "stiffness", config.handStiffness, false);
  if (!k) return std::unexpected(k.error());
  auto c = readNonNegative(hand, "damping", config.handDamping, false);
  if (!c) return std::unexpected(c.error());
  // Semi-implicit Euler at 1 ms stays stable and non-oscillating well inside these bounds.
  const double dt = nsToSeconds(SimHaptic::kStepNs);
  if (*k * dt * dt / config.massKg > 0.5)
    return hand.find("stiffness")->error("too stiff for the 1 ms step with mass_kg " +
                                         std::to_string(config.massKg));
  if ((*c + config.dampingNsPerM) * dt / config.massKg > 0.5)
    return hand.find("damping")->error("too much damping for the 1 ms step with mass_kg " +
                                       std::to_string(config.massKg));
  config.handStiffness = *k;
  config.handDamping = *c;
  if (const ParamNode* targets = hand.find("targets"); targets != nullptr && !targets->isNull())
    return parseTargets(*targets, config);
  return {};
}

Status parseButtons(const ParamNode& buttons, SimHapticConfig& config) {
  if (buttons.isNull()) return {};
  if (!buttons.isList()) return buttons.error("expected a list of {at, hold}");
  for (const ParamNode& item : buttons.items()) {
    if (!item.isMap()) return item.error("expected a map {at, hold, button}");
    if (auto s = item.checkKeys({"at", "hold", "button"}); !s) return s;
    auto at = item.get<double>("at");
    if (!at) return std::unexpected(at.error());
    auto hold = item.get<double>("hold");
    if (!hold) return std::unexpected(hold.error());
    if (*hold <= 0) return item.find("hold")->error("must be > 0");
    auto button = item.getOr<int>("button", 0);
    if (!button) return std::unexpected(button.error());
    if (*button < 0 || *button > 7) return item.find("button")->error("must be in 0..7");
    config.buttonPresses.push_back({*at, *hold, *button});
  }
  return {};
}

}  // namespace

KinematicChain SimHapticGeometry::chain() {
  const Eigen::Vector3d pitchAxis(-1, 0, 0);  // positive angles raise the arm
  KinematicChain chain;
  chain.links.push_back({"base", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                         Eigen::Vector3d(0, 0, kShoulderHeight), 0.03});
  chain.links.push_back({"upper_arm", Eigen::Vector3d::Zero(), pitchAxis,
                         Eigen::Vector3d(0, -kUpperArm, 0), kLinkRadius});
  chain.links.push_back({"forearm", Eigen::Vector3d::Zero(), pitchAxis,
                         Eigen::Vector3d(0, -kForearm, 0), kLinkRadius});
  // The stylus has no joint here (the Omni's gimbal is passive and unsensed in this sim).
  chain.links.push_back(
      {"stylus", Eigen::Vector3d::Zero(), stylusVector().normalized(), stylusVector(), 0.008});
  return chain;
}

// The tip stays in the vertical plane at the yaw angle, so yaw comes first; the rest
// is a planar two-link arm whose second link runs from the elbow to the stylus tip.
std::array<double, kMaxHapticJoints> SimHapticGeometry::inverseKinematics(
    const Eigen::Vector3d& tip) {
  const Eigen::Vector3d s = stylusVector();
  const double reach2 = kForearm - s.y();  // along the forearm (its -y) and up (its z)
  const double up2 = s.z();
  const double l2 = std::hypot(reach2, up2);
  const double phi = std::atan2(up2, reach2);
  const double r = std::hypot(tip.x(), tip.y());
  const double h = tip.z() - kShoulderHeight;
  const double d = std::clamp(
      (r * r + h * h - kUpperArm * kUpperArm - l2 * l2) / (2 * kUpperArm * l2), -1.0, 1.0);
  const double beta = -std::acos(d);  // elbow up, as on the Omni
  std::array<double, kMaxHapticJoints> q{};
  q[0] = std::atan2(tip.x(), -tip.y());
  q[1] = std::atan2(h, r) - std::atan2(l2 * std::sin(beta), kUpperArm + l2 * std::cos(beta));
  q[2] = beta - phi;
  for (int i = 0; i < 3; ++i) q[i] = std::clamp(q[i], kJointMin[i], kJointMax[i]);
  return q;
}

Eigen::Isometry3d SimHapticGeometry::forwardKinematics(
    const std::array<double, kMaxHapticJoints>& q) {
  const KinematicChain c = chain();
  Eigen::Isometry3d t = linkPoses(c, q).back();
  t.translate(c.links.back().end);
  return t;
}

Result<SimHapticConfig> parseSimHapticConfig(const ParamNode& params, const ParamNode& scenario) {
  SimHapticConfig config;
  if (auto s = parseDeviceParams(params, config); !s) return std::unexpected(s.error());
  if (!scenario.isNull()) {
    if (auto s = scenario.checkKeys({"hand", "buttons", "base", "true_base", "tip_noise_mm", "grip", "rated_force_n"}); !s)
      return std::unexpected(s.error());
    auto rated = readNonNegative(scenario, "rated_force_n", config.limits.maxForceN, true);
    if (!rated) return std::unexpected(rated.error());
    config.ratedForceN = *rated;
    auto noise = readNonNegative(scenario, "tip_noise_mm", 0, false);
    if (!noise) return std::unexpected(noise.error());
    config.tipNoiseM = *noise * 1e-3;
    if (const ParamNode* base = scenario.find("true_base")) {
      if (!base->isMap()) return base->error("expected a map {position, rpy_deg}");
      if (auto s = base->checkKeys({"position", "rpy_deg"}); !s) return std::unexpected(s.error());
      auto pose = config::parsePose(*base);
      if (!pose) return std::unexpected(pose.error());
      config.trueBase = *pose;
    }
    if (const ParamNode* hand = scenario.find("hand"))
      if (auto s = parseHand(*hand, config); !s) return std::unexpected(s.error());
    if (config.handInBoardFrame && !config.trueBase)
      return scenario.find("hand")->error("frame: board needs the scenario's true_base (where the arm stands)");
    if (config.handInBoardFrame)  // the arm's own frame from here on
      for (auto& target : config.handTargets) target.position = config.trueBase->inverse() * target.position;
    if (const ParamNode* buttons = scenario.find("buttons"))
      if (auto s = parseButtons(*buttons, config); !s) return std::unexpected(s.error());
  }
  return config;
}

SimHaptic::SimHaptic(std::string name, std::shared_ptr<SimArm> arm, std::shared_ptr<SimClock> clock)
    : lifecycle_(std::move(name)),
      arm_(std::move(arm)),
      config_(arm_->config()),
      clock_(std::move(clock)),
      chain_(SimHapticGeometry::chain()) {}

DeviceState SimHaptic::state() const {
  std::lock_guard lock(mutex_);
  return lifecycle_.state();
}

Status SimHaptic::start() {
  std::lock_guard lock(mutex_);
  if (auto s = lifecycle_.toRunning(); !s) return s;
  clock_->start();
  return {};
}

Status SimHaptic::stop() {
  std::lock_guard lock(mutex_);
  if (auto s = lifecycle_.toStopped(); !s) return s;
  arm_->clearCommand();  // a stopped device's amplifiers are off
  return {};
}

std::string SimHaptic::describe() const {
  char text[160];
  std::snprintf(text, sizeof text,
                "sim haptic (Omni-like, 3 joints), max force %.2g N, servo %.0f Hz, hand %.0f N/m, "
                "%zu hand targets",
                config_.limits.maxForceN, config_.limits.nominalServoHz, config_.handStiffness,
                config_.handTargets.size());
  return text + config_.disconnect.describe();
}

Eigen::Vector3d SimHaptic::handTarget(double t) const { return arm_->handTarget(t); }

Status SimHaptic::requireConnected(const char* operation, TimestampNs nowNs) const {
  if (!config_.disconnect.contains(nowNs)) return {};
  return fail(ErrorCode::Disconnected, "device '" + lifecycle_.name() + "': " + operation +
                                           "(): simulated disconnect (faults.disconnect_at)");
}

Result<HapticState> SimHaptic::readState() {
  std::lock_guard lock(mutex_);
  if (auto s = lifecycle_.require(DeviceState::Running, "readState"); !s)
    return std::unexpected(s.error());
  const TimestampNs nowNs = secondsToNs(clock_->now());
  const SimArm::Snapshot arm = arm_->advance(nowNs);
  if (auto s = requireConnected("readState", nowNs); !s) return std::unexpected(s.error());
  HapticState state;
  state.timestamp = clock_->baseNs() + arm.simNs;
  state.jointCount = 3;
  state.jointAngles = SimHapticGeometry::inverseKinematics(arm.position);
  Eigen::Isometry3d tip = linkPoses(chain_, state.jointAngles).back();
  tip.translate(chain_.links.back().end);
  state.T_base_tip = tip;
  // (tip noise: a hand that does not hold the tip still; the arm itself stays exact)
  if (config_.tipNoiseM > 0)
    state.T_base_tip.translation() += config_.tipNoiseM * Eigen::Vector3d(noise_(rng_), noise_(rng_), noise_(rng_));
  state.tipVelocity = arm.velocity;
  state.appliedForce = arm.commanded;
  state.buttons = arm_->buttonsAt(nsToSeconds(arm.simNs));
  return state;
}

Result<Eigen::Vector3d> SimHaptic::commandForce(const Eigen::Vector3d& forceN) {
  std::lock_guard lock(mutex_);
  if (auto s = lifecycle_.require(DeviceState::Running, "commandForce"); !s)
    return std::unexpected(s.error());
  const TimestampNs nowNs = secondsToNs(clock_->now());
  arm_->advance(nowNs);  // the old force acted until now
  if (auto s = requireConnected("commandForce", nowNs); !s) return std::unexpected(s.error());
  const Eigen::Vector3d clamped = clampForce(forceN, config_.limits.maxForceN);
  arm_->command(nowNs, clamped);
  return clamped;
}

std::optional<ForceAudit> SimHaptic::forceAudit() const { return arm_->forceAudit(); }

// The device shares its arm with the sim camera (sim_arm.hpp), so it is made from the
// rig's one arm rather than from its config alone.
Result<std::unique_ptr<HapticDevice>> makeSimHaptic(const DeviceRequest& request) {
  auto clock = sharedClock(request);
  if (!clock) return std::unexpected(clock.error());
  auto config = parseSimHapticConfig(request.params, scenarioSection(request, "haptic"));
  if (!config) return std::unexpected(config.error());
  auto arm = sharedArm(request, *config);
  if (!arm) return std::unexpected(arm.error());
  auto device = std::make_unique<SimHaptic>(request.name, std::move(*arm), *clock);
  request.context.provide<SimHapticFacts>(kSimHapticKey,
                                          std::make_shared<const SimHapticFacts>(SimHapticFacts{device->trueBasePose()}));
  // In fast pace, reading the arm is what moves the simulated time: whoever paces the reads
  // (a haptic loop, a calibration) moves the clock itself (hal/stepped_clock.hpp).
  if (!(*clock)->realtime()) {
    std::shared_ptr<SteppedClock> stepped = *clock;
    auto offered = request.context.shared<SteppedClock>(kHapticSteppedClockKey, [&]() -> Result<std::shared_ptr<SteppedClock>> { return stepped; });
    if (!offered) return std::unexpected(offered.error());
  }
  return device;
}

}  // namespace imp::sim
