#include "sim_devices/sim_switch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

std::string formatSeconds(TimestampNs ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", nsToSeconds(ns));
  return text;
}

// A non-negative time in seconds (sim seconds or a duration) at `key`, else the fallback.
Result<double> readSeconds(const ParamNode& node, std::string_view key, double fallback,
                           bool strictlyPositive = false) {
  auto value = node.getOr<double>(key, fallback);
  if (!value) return value;
  if (*value < 0 || (strictlyPositive && *value == 0))
    return node.find(key)->error(strictlyPositive ? "must be > 0" : "must be >= 0");
  return value;
}

Status parseBounce(const ParamNode& bounce, SimSwitchConfig& config) {
  if (bounce.isNull()) return {};
  if (!bounce.isMap()) return bounce.error("expected a map {count, interval_ms}");
  if (auto s = bounce.checkKeys({"count", "interval_ms"}); !s) return s;
  auto count = bounce.getOr<int>("count", 0);
  if (!count) return std::unexpected(count.error());
  if (*count < 0) return bounce.find("count")->error("must be >= 0");
  auto intervalMs = readSeconds(bounce, "interval_ms", 1.0, true);
  if (!intervalMs) return std::unexpected(intervalMs.error());
  config.bounceCount = *count;
  config.bounceIntervalNs = secondsToNs(*intervalMs * 1e-3);
  return {};
}

Status parsePresses(const ParamNode& scenario, SimSwitchConfig& config) {
  if (scenario.isNull()) return {};
  if (auto s = scenario.checkKeys({"presses"}); !s) return s;
  const ParamNode* presses = scenario.find("presses");
  if (presses == nullptr || presses->isNull()) return {};
  if (!presses->isList()) return presses->error("expected a list of {at, hold}");
  // The bounce tail of an edge must end before the next edge, or the levels interleave.
  const TimestampNs bounceNs = 2 * config.bounceCount * config.bounceIntervalNs;
  TimestampNs previousEnd = -1;
  for (const ParamNode& item : presses->items()) {
    if (!item.isMap()) return item.error("expected a map {at, hold}");
    if (auto s = item.checkKeys({"at", "hold"}); !s) return s;
    auto at = item.get<double>("at");
    if (!at) return std::unexpected(at.error());
    if (*at < 0) return item.find("at")->error("must be >= 0");
    auto hold = item.get<double>("hold");
    if (!hold) return std::unexpected(hold.error());
    if (*hold <= 0) return item.find("hold")->error("must be > 0");
    SimSwitchConfig::Press press{secondsToNs(*at), secondsToNs(*hold)};
    if (press.atNs <= previousEnd)
      return item.find("at")->error("press starts before the previous one (plus its bounce) ends");
    if (press.holdNs <= bounceNs)
      return item.find("hold")->error("press is shorter than the bounce of faults.bounce");
    previousEnd = press.atNs + press.holdNs + bounceNs;
    config.presses.push_back(press);
  }
  return {};
}

}  // namespace

std::string DisconnectWindow::describe() const {
  if (!enabled()) return "";
  if (endNs == std::numeric_limits<TimestampNs>::max())
    return ", disconnect at " + formatSeconds(beginNs) + " s";
  return ", disconnect " + formatSeconds(beginNs) + "-" + formatSeconds(endNs) + " s";
}

Status checkPollable(const Lifecycle& lifecycle, const DisconnectWindow& window, TimestampNs nowNs) {
  if (auto s = lifecycle.require(DeviceState::Running, "poll"); !s) return s;
  if (window.contains(nowNs))
    return fail(ErrorCode::Disconnected, "device '" + lifecycle.name() + "': simulated disconnect (faults.disconnect_at)");
  return {};
}

Result<DisconnectWindow> parseDisconnectWindow(const ParamNode& faults) {
  DisconnectWindow window;
  if (faults.isNull()) return window;
  const ParamNode* reconnect = faults.find("reconnect_at");
  if (!faults.has("disconnect_at")) {
    if (reconnect != nullptr) return reconnect->error("reconnect_at needs disconnect_at");
    return window;
  }
  auto begin = readSeconds(faults, "disconnect_at", 0.0);
  if (!begin) return std::unexpected(begin.error());
  window.beginNs = secondsToNs(*begin);
  if (reconnect != nullptr) {
    auto end = reconnect->as<double>();
    if (!end) return std::unexpected(end.error());
    if (*end <= *begin) return reconnect->error("must be later than disconnect_at");
    window.endNs = secondsToNs(*end);
  }
  return window;
}

Result<SimSwitchConfig> parseSimSwitchConfig(const ParamNode& params, const ParamNode& scenario) {
  SimSwitchConfig config;
  if (auto s = params.checkKeys({"backend", "required", "debounce_ms", "faults"}); !s)
    return std::unexpected(s.error());
  auto debounceMs = readSeconds(params, "debounce_ms", 5.0);
  if (!debounceMs) return std::unexpected(debounceMs.error());
  config.debounceNs = secondsToNs(*debounceMs * 1e-3);
  if (const ParamNode* faults = params.find("faults"); faults != nullptr && !faults->isNull()) {
    if (!faults->isMap()) return faults->error("expected a map");
    if (auto s = faults->checkKeys({"bounce", "disconnect_at", "reconnect_at"}); !s)
      return std::unexpected(s.error());
    if (const ParamNode* bounce = faults->find("bounce"))
      if (auto s = parseBounce(*bounce, config); !s) return std::unexpected(s.error());
    auto window = parseDisconnectWindow(*faults);
    if (!window) return std::unexpected(window.error());
    config.disconnect = *window;
  }
  if (auto s = parsePresses(scenario, config); !s) return std::unexpected(s.error());
  return config;
}

SimSwitch::SimSwitch(std::string name, SimSwitchConfig config, std::shared_ptr<SimClock> clock)
    : lifecycle_(std::move(name)),
      config_(std::move(config)),
      clock_(std::move(clock)),
      edges_(applyDisconnect(rawTimeline(config_), config_.disconnect)),
      debouncer_(config_.debounceNs) {}

void SimSwitch::appendEdge(std::vector<RawEdge>& edges, TimestampNs t, bool level,
                           const SimSwitchConfig& config) {
  edges.push_back({t, level});
  for (int i = 0; i < 2 * config.bounceCount; ++i)
    edges.push_back({t + (i + 1) * config.bounceIntervalNs, (i % 2 == 0) ? !level : level});
}

std::vector<SimSwitch::RawEdge> SimSwitch::rawTimeline(const SimSwitchConfig& config) {
  std::vector<RawEdge> edges;
  for (const auto& press : config.presses) {
    appendEdge(edges, press.atNs, true, config);
    appendEdge(edges, press.atNs + press.holdNs, false, config);
  }
  return edges;
}

// A real unplugged switch sees nothing; on re-plug the driver reads the contact's
// level once, which shows up as one edge at reconnect time if it changed meanwhile.
std::vector<SimSwitch::RawEdge> SimSwitch::applyDisconnect(const std::vector<RawEdge>& edges,
                                                           const DisconnectWindow& window) {
  if (!window.enabled()) return edges;
  std::vector<RawEdge> kept;
  bool levelBefore = false;
  bool level = false;
  bool resynced = false;
  for (const RawEdge& edge : edges) {
    if (edge.simNs >= window.endNs && !resynced) {
      resynced = true;
      if (level != levelBefore) kept.push_back({window.endNs, level});
    }
    if (edge.simNs < window.beginNs) levelBefore = edge.pressed;
    level = edge.pressed;
    if (!window.contains(edge.simNs)) kept.push_back(edge);
  }
  if (!resynced && window.endNs != std::numeric_limits<TimestampNs>::max() && level != levelBefore)
    kept.push_back({window.endNs, level});
  return kept;
}

Status SimSwitch::start() {
  if (auto s = lifecycle_.toRunning(); !s) return s;
  clock_->start();
  return {};
}

std::string SimSwitch::describe() const {
  std::string text = "sim switch, debounce " + formatSeconds(config_.debounceNs * 1000) + " ms, " +
                     std::to_string(config_.presses.size()) + " scripted presses";
  if (config_.bounceCount > 0)
    text += ", bounce " + std::to_string(config_.bounceCount) + "x" +
            formatSeconds(config_.bounceIntervalNs * 1000) + " ms";
  return text + config_.disconnect.describe();
}

std::size_t SimSwitch::publish(std::optional<SwitchEvent> event, std::vector<SwitchEvent>& out) {
  if (!event) return 0;
  event->timestamp += clock_->baseNs();  // the debouncer runs in sim ns
  out.push_back(*event);
  return 1;
}

Result<std::size_t> SimSwitch::poll(std::vector<SwitchEvent>& out) {
  const TimestampNs nowNs = secondsToNs(clock_->now());
  if (auto s = checkPollable(lifecycle_, config_.disconnect, nowNs); !s) return std::unexpected(s.error());
  std::size_t count = 0;
  for (; nextEdge_ < edges_.size() && edges_[nextEdge_].simNs <= nowNs; ++nextEdge_) {
    const RawEdge& edge = edges_[nextEdge_];
    count += publish(debouncer_.settle(edge.simNs), out);
    count += publish(debouncer_.onRawEdge(edge.simNs, edge.pressed), out);
  }
  count += publish(debouncer_.settle(nowNs), out);
  return count;
}

Result<std::unique_ptr<Switch>> makeSimSwitch(const DeviceRequest& request) {
  return makeScriptedDevice<Switch, SimSwitch>(request, "switch", parseSimSwitchConfig);
}

}  // namespace imp::sim
