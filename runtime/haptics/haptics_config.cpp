#include "runtime/haptics/haptics_config.hpp"

#include <cstdio>

#include "hal/servo_rate.hpp"
#include "runtime/core/config_files.hpp"

namespace imp::haptics {
namespace {

Result<double> positiveOr(const ParamNode& node, std::string_view key, double fallback, bool zeroAllowed = false) {
  auto v = node.getOr<double>(key, fallback);
  if (!v) return v;
  if (!(*v > 0 || (zeroAllowed && *v == 0))) return node.find(key)->error(zeroAllowed ? "must be >= 0" : "must be > 0");
  return v;
}

// An upper bound for a key positiveOr read: a typo such as 1e300 would otherwise be taken, and
// a stall limit, a ramp or a damping that never takes effect turns the safety off with no word
// (issue 30, hostile pass 4, case 24). `why` says what the bound keeps.
Result<double> atMost(const ParamNode& node, std::string_view key, Result<double> v, double most, const char* why) {
  if (!v || *v <= most) return v;
  char bound[32];
  std::snprintf(bound, sizeof bound, "%g", most);
  return node.find(key)->error(std::string("must be <= ") + bound + " (" + why + ")");
}

Status parseOrientation(const ParamNode& node, CouplingGains& gains) {
  if (!node.isMap()) return node.error("expected a map {frequency_hz, damping_ratio}");
  if (auto s = node.checkKeys({"frequency_hz", "damping_ratio"}); !s) return s;
  auto hz = positiveOr(node, "frequency_hz", gains.orientationHz, true);
  auto zeta = atMost(node, "damping_ratio", positiveOr(node, "damping_ratio", gains.orientationDampingRatio, true), 2,
                     "1 is critical damping; more only slows the tool's turn");
  if (!hz) return std::unexpected(hz.error());
  if (!zeta) return std::unexpected(zeta.error());
  gains.orientationHz = *hz;
  gains.orientationDampingRatio = *zeta;
  return {};
}

Status parseCoupling(const ParamNode& node, CouplingGains& gains) {
  if (!node.isMap()) return node.error("expected a map {stiffness_n_per_m, damping_ns_per_m, orientation}");
  if (auto s = node.checkKeys({"stiffness_n_per_m", "damping_ns_per_m", "orientation"}); !s) return s;
  auto k = positiveOr(node, "stiffness_n_per_m", gains.stiffnessNPerM);
  auto b = positiveOr(node, "damping_ns_per_m", gains.dampingNsPerM, true);
  if (!k) return std::unexpected(k.error());
  if (!b) return std::unexpected(b.error());
  gains.stiffnessNPerM = *k;
  gains.dampingNsPerM = *b;
  if (const ParamNode* o = node.find("orientation")) return parseOrientation(*o, gains);
  return {};
}

Status parseWatchdog(const ParamNode& node, WatchdogSettings& w) {
  if (!node.isMap()) return node.error("expected a map {servo_stall_ms, physics_stall_ms}");
  if (auto s = node.checkKeys({"servo_stall_ms", "physics_stall_ms"}); !s) return s;
  auto servo = atMost(node, "servo_stall_ms", positiveOr(node, "servo_stall_ms", w.servoStallMs), 100,
                      "a longer stall keeps the force on a stalled loop");
  auto physics = atMost(node, "physics_stall_ms", positiveOr(node, "physics_stall_ms", w.physicsStallMs), 100,
                        "a longer stall keeps the force on a stalled loop");
  if (!servo) return std::unexpected(servo.error());
  if (!physics) return std::unexpected(physics.error());
  w.servoStallMs = *servo;
  w.physicsStallMs = *physics;
  return {};
}

Status parseRealtime(const ParamNode& node, RealtimeSettings& rt) {
  if (!node.isMap()) return node.error("expected a map {enabled, priority, lock_memory}");
  if (auto s = node.checkKeys({"enabled", "priority", "lock_memory"}); !s) return s;
  auto enabled = node.getOr<bool>("enabled", rt.enabled);
  auto priority = node.getOr<int>("priority", rt.priority);
  auto lock = node.getOr<bool>("lock_memory", rt.lockMemory);
  if (!enabled) return std::unexpected(enabled.error());
  if (!priority) return std::unexpected(priority.error());
  if (!lock) return std::unexpected(lock.error());
  // Room for physics 10 below and the watchdog 5 above (SCHED_FIFO is 1..99).
  if (*priority < 11 || *priority > 94) return node.find("priority")->error("must be in 11..94");
  rt = {*enabled, *priority, *lock};
  return {};
}

template <class T, class Load>
Result<T> loadNamed(const ParamNode& section, std::string_view key, Load load) {
  auto path = section.get<std::string>(key);
  if (!path) return std::unexpected(path.error());
  auto loaded = load(config::resolveRelative(section.file(), *path));
  if (!loaded) return section.find(key)->error(loaded.error().message, loaded.error().code);
  return loaded;
}

Status parseRates(const ParamNode& section, HapticsConfig& c) {
  auto servo = readServoHz(section, "servo_hz", c.servoHz, true);
  auto physics = positiveOr(section, "physics_hz", c.physicsHz);
  auto ramp = atMost(section, "ramp_s", positiveOr(section, "ramp_s", c.rampS, true), 10,
                     "forces ramp in at the start and after a stall");
  auto history = positiveOr(section, "history_s", c.historyS);
  for (const auto* r : {&servo, &physics, &ramp, &history})
    if (!*r) return std::unexpected(r->error());
  if (*physics < 100 || *physics > 10000) return section.find("physics_hz")->error("must be in 100..10000");
  if (*history > 3600) return section.find("history_s")->error("must be <= 3600");
  c.servoHz = *servo;
  c.physicsHz = *physics;
  c.rampS = *ramp;
  c.historyS = *history;
  return {};
}

}  // namespace

Result<HapticsConfig> parseHapticsConfig(const ParamNode& section) {
  if (!section.isMap()) return section.error("expected a map {scene, calibration, ...}");
  if (auto s = section.checkKeys({"scene", "calibration", "servo_hz", "physics_hz", "coupling", "ramp_s", "watchdog",
                                  "realtime", "history_s"});
      !s)
    return std::unexpected(s.error());
  HapticsConfig c;
  auto scene = loadNamed<Scene>(section, "scene", loadScene);
  if (!scene) return std::unexpected(scene.error());
  c.scene = std::move(*scene);
  auto calibration = loadNamed<HapticCalibration>(section, "calibration", loadHapticCalibration);
  if (!calibration) return std::unexpected(calibration.error());
  c.calibration = std::move(*calibration);
  if (auto s = parseRates(section, c); !s) return std::unexpected(s.error());
  if (const ParamNode* n = section.find("coupling"))
    if (auto s = parseCoupling(*n, c.coupling); !s) return std::unexpected(s.error());
  if (const ParamNode* n = section.find("watchdog"))
    if (auto s = parseWatchdog(*n, c.watchdog); !s) return std::unexpected(s.error());
  if (const ParamNode* n = section.find("realtime"))
    if (auto s = parseRealtime(*n, c.realtime); !s) return std::unexpected(s.error());
  return c;
}

}  // namespace imp::haptics
