#include "runtime/pipeline/behavior_bridge.hpp"

#include <cmath>
#include <cstdio>

namespace imp::pipeline {
namespace {

int indexOf(const behavior::Behavior& m, const char* name) { return m.stateIndex(name).value_or(-1); }

}  // namespace

BehaviorBridge::BehaviorBridge(behavior::Behavior& model)
    : model_(model), md_(indexOf(model, "md")), mu_(indexOf(model, "mu")), sd_(indexOf(model, "sd")),
      su_(indexOf(model, "su")), mode_(indexOf(model, "mode")) {
  line_.reserve(64);
}

bool BehaviorBridge::forward(const interaction::InteractionEvent& ev) {
  using Type = interaction::InteractionEvent::Type;
  if (ev.type == Type::ButtonReleased) return true;
  const auto id = model_.eventId(ev.id());
  if (!id) return false;
  const double v = ev.type == Type::KnobRotated ? ev.angleRad * 180.0 / M_PI : 1.0;
  if (!model_.send(*id, v, ev.timestamp)) return false;
  ++sent_;
  return true;
}

double BehaviorBridge::value(int index) const {
  return index >= 0 && static_cast<std::size_t>(index) < state_.values.size() ? state_.values[static_cast<std::size_t>(index)] : 0.0;
}

const std::string& BehaviorBridge::refresh() {
  if (!model_.latest(state_) || state_.step == 0) return line_;
  char buf[64];
  static const char* kModes[] = {"OFF", "TEST", "ON"};
  const int mode = static_cast<int>(value(mode_));
  std::snprintf(buf, sizeof buf, "%s %d%d:%d%d", mode >= 0 && mode < 3 ? kModes[mode] : "?", static_cast<int>(value(md_)),
                static_cast<int>(value(mu_)), static_cast<int>(value(sd_)), static_cast<int>(value(su_)));
  line_ = buf;
  return line_;
}

}  // namespace imp::pipeline
