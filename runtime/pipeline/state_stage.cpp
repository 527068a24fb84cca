#include "runtime/pipeline/state_stage.hpp"

#include <cmath>
#include <cstdio>

namespace imp::pipeline {
namespace {

int indexOf(const behavior::Behavior* m, const char* name) {
  return m != nullptr ? m->stateIndex(name).value_or(-1) : -1;
}

}  // namespace

StateStage::StateStage(std::shared_ptr<behavior::Behavior> model, const product::Prototype* prototype)
    : model_(std::move(model)), md_(indexOf(model_.get(), "md")), mu_(indexOf(model_.get(), "mu")),
      sd_(indexOf(model_.get(), "sd")), su_(indexOf(model_.get(), "su")), mode_(indexOf(model_.get(), "mode")) {
  line_.reserve(64);
  if (prototype != nullptr) {
    mapper_.emplace(prototype->outputs, model_ ? model_->stateNames() : std::vector<std::string>{});
    mapper_->blank(outputs_);
  }
}

const std::vector<std::string>& StateStage::missingOutputs() const {
  static const std::vector<std::string> none;
  return mapper_ && model_ ? mapper_->missing() : none;
}

StateOutput StateStage::process(const StateInput& in) {
  StateOutput out;
  if (model_) {
    for (const interaction::InteractionEvent& ev : in.events)
      if (!forward(ev) && out.refused++ == 0) out.firstRefused = &ev;
    if (model_->latest(state_) && state_.step != 0) refreshLine();
    if (mapper_) mapper_->map(state_, in.timeS, outputs_);
  }
  out.line = &line_;
  out.outputs = mapper_ ? &outputs_ : nullptr;
  return out;
}

bool StateStage::forward(const interaction::InteractionEvent& ev) {
  using Type = interaction::InteractionEvent::Type;
  if (ev.type == Type::ButtonReleased) return true;  // releases are not model events
  const auto id = model_->eventId(ev.id());
  if (!id) return false;
  const double v = ev.type == Type::KnobRotated ? ev.angleRad * 180.0 / M_PI : 1.0;
  if (!model_->send(*id, v, ev.timestamp)) return false;
  ++sent_;
  return true;
}

double StateStage::value(int index) const {
  return index >= 0 && static_cast<std::size_t>(index) < state_.values.size() ? state_.values[static_cast<std::size_t>(index)] : 0.0;
}

void StateStage::refreshLine() {
  char buf[64];
  static const char* kModes[] = {"OFF", "TEST", "ON"};
  const int mode = static_cast<int>(value(mode_));
  std::snprintf(buf, sizeof buf, "%s %d%d:%d%d", mode >= 0 && mode < 3 ? kModes[mode] : "?", static_cast<int>(value(md_)),
                static_cast<int>(value(mu_)), static_cast<int>(value(sd_)), static_cast<int>(value(su_)));
  line_ = buf;
}

}  // namespace imp::pipeline
