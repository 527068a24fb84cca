#include "sim_devices/sim_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <utility>

#include "sim_devices/sim_context.hpp"

namespace imp::sim {
namespace {

Status parseFaults(const ParamNode& faults, SimEncoderConfig& config) {
  if (faults.isNull()) return {};
  if (!faults.isMap()) return faults.error("expected a map");
  if (auto s = faults.checkKeys(
          {"missed_transition_probability", "seed", "disconnect_at", "reconnect_at"});
      !s)
    return s;
  auto p = faults.getOr<double>("missed_transition_probability", 0.0);
  if (!p) return std::unexpected(p.error());
  if (*p < 0 || *p > 1) return faults.find("missed_transition_probability")->error("must be in [0, 1]");
  auto seed = faults.getOr<std::int64_t>("seed", 0);
  if (!seed) return std::unexpected(seed.error());
  if (*seed < 0 || *seed > 0xffffffffLL)
    return faults.find("seed")->error("must be in [0, 4294967295]");
  auto window = parseDisconnectWindow(faults);
  if (!window) return std::unexpected(window.error());
  config.missedTransitionProbability = *p;
  config.seed = static_cast<std::uint32_t>(*seed);
  config.disconnect = *window;
  return {};
}

Result<SimEncoderConfig::Turn> parseTurn(const ParamNode& item) {
  if (!item.isMap()) return item.error("expected a map {at, duration, counts}");
  if (auto s = item.checkKeys({"at", "duration", "counts"}); !s) return std::unexpected(s.error());
  auto at = item.get<double>("at");
  if (!at) return std::unexpected(at.error());
  if (*at < 0) return item.find("at")->error("must be >= 0");
  auto duration = item.getOr<double>("duration", 0.0);
  if (!duration) return std::unexpected(duration.error());
  if (*duration < 0) return item.find("duration")->error("must be >= 0");
  auto counts = item.get<int>("counts");
  if (!counts) return std::unexpected(counts.error());
  return SimEncoderConfig::Turn{secondsToNs(*at), secondsToNs(*duration), *counts};
}

Status parseTurns(const ParamNode& scenario, SimEncoderConfig& config) {
  if (scenario.isNull()) return {};
  if (auto s = scenario.checkKeys({"turns"}); !s) return s;
  const ParamNode* turns = scenario.find("turns");
  if (turns == nullptr || turns->isNull()) return {};
  if (!turns->isList()) return turns->error("expected a list of {at, duration, counts}");
  for (const ParamNode& item : turns->items()) {
    auto turn = parseTurn(item);
    if (!turn) return std::unexpected(turn.error());
    config.turns.push_back(*turn);
  }
  return {};
}

}  // namespace

Result<SimEncoderConfig> parseSimEncoderConfig(const ParamNode& params, const ParamNode& scenario) {
  SimEncoderConfig config;
  if (auto s = params.checkKeys({"backend", "required", "counts_per_revolution", "faults"}); !s)
    return std::unexpected(s.error());
  auto cpr = params.getOr<int>("counts_per_revolution", 96);
  if (!cpr) return std::unexpected(cpr.error());
  if (*cpr <= 0) return params.find("counts_per_revolution")->error("must be > 0");
  config.countsPerRevolution = *cpr;
  if (const ParamNode* faults = params.find("faults"))
    if (auto s = parseFaults(*faults, config); !s) return std::unexpected(s.error());
  if (auto s = parseTurns(scenario, config); !s) return std::unexpected(s.error());
  return config;
}

SimEncoder::SimEncoder(std::string name, SimEncoderConfig config, std::shared_ptr<SimClock> clock)
    : lifecycle_(std::move(name)), config_(std::move(config)), clock_(std::move(clock)),
      counter_(config_.countsPerRevolution) {
  transitions_ = timeline();
}

// Decided once, up front, so the outcome does not depend on how often anyone polls.
std::vector<SimEncoder::Transition> SimEncoder::timeline() {
  std::vector<Transition> all;
  for (const auto& turn : config_.turns) {
    const std::int64_t n = std::abs(static_cast<std::int64_t>(turn.counts));
    const std::int32_t step = turn.counts > 0 ? 1 : -1;
    for (std::int64_t k = 1; k <= n; ++k)
      all.push_back({turn.atNs + turn.durationNs * k / n, step});
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Transition& a, const Transition& b) { return a.simNs < b.simNs; });
  // mt19937's output is fixed by the standard (the distributions are not), so a
  // plain threshold on it gives the same drops on every platform.
  std::mt19937 rng(config_.seed);
  const double threshold = config_.missedTransitionProbability * 4294967296.0;
  std::vector<Transition> kept;
  for (const Transition& t : all) {
    const bool missed = static_cast<double>(rng()) < threshold;
    if (missed || config_.disconnect.contains(t.simNs)) {
      ++dropped_;
      continue;
    }
    kept.push_back(t);
  }
  return kept;
}

Status SimEncoder::start() {
  if (auto s = lifecycle_.toRunning(); !s) return s;
  clock_->start();
  return {};
}

std::string SimEncoder::describe() const {
  std::string text = "sim encoder, " + std::to_string(config_.countsPerRevolution) +
                     " counts/rev, " + std::to_string(config_.turns.size()) + " scripted turns";
  if (config_.missedTransitionProbability > 0)
    text += ", misses " + std::to_string(config_.missedTransitionProbability) + " (seed " +
            std::to_string(config_.seed) + ")";
  return text + config_.disconnect.describe();
}

Result<std::size_t> SimEncoder::poll(std::vector<EncoderEvent>& out) {
  const TimestampNs nowNs = secondsToNs(clock_->now());
  if (auto s = checkPollable(lifecycle_, config_.disconnect, nowNs); !s) return std::unexpected(s.error());
  std::size_t emitted = 0;
  for (; next_ < transitions_.size() && transitions_[next_].simNs <= nowNs; ++next_) {
    const Transition& t = transitions_[next_];
    out.push_back(counter_.step(clock_->baseNs() + t.simNs, t.step));
    ++emitted;
  }
  return emitted;
}

Result<std::unique_ptr<Encoder>> makeSimEncoder(const DeviceRequest& request) {
  return makeScriptedDevice<Encoder, SimEncoder>(request, "encoder", parseSimEncoderConfig);
}

}  // namespace imp::sim
