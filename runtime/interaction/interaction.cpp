#include "runtime/interaction/interaction.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/core/log.hpp"

namespace imp::interaction {

const char* toString(InteractionEvent::Type type) {
  switch (type) {
    case InteractionEvent::Type::ButtonPressed: return "button_pressed";
    case InteractionEvent::Type::ButtonReleased: return "button_released";
    case InteractionEvent::Type::KnobRotated: return "knob_rotated";
  }
  return "?";
}

Interaction::Interaction(const product::Prototype& model, int countsPerRevolution, std::size_t queueCapacity)
    : knob_(model.firstKnob()), queue_(queueCapacity) {
  drained_.reserve(queue_.capacity());  // process() never allocates
  if (knob_ != nullptr && countsPerRevolution > 0) {
    radPerCount_ = 2 * M_PI / countsPerRevolution;
    rangeCounts_ = knob_->endless ? countsPerRevolution
                                  : static_cast<std::int64_t>(std::floor((knob_->angleMaxRad - knob_->angleMinRad) / radPerCount_ + 1e-9));
  }
}

void Interaction::send(InteractionEvent::Type type, const product::Control& control, TimestampNs t, double angle) {
  InteractionEvent e;
  e.type = type;
  const std::size_t n = std::min(control.id.size(), e.control.size() - 1);
  std::memcpy(e.control.data(), control.id.data(), n);
  e.angleRad = angle;
  e.timestamp = t;
  e.sequence = sequence_ + 1;
  if (!queue_.tryPush(e)) {
    // The number is not used, so the consumer still sees no gap for what did arrive.
    ++stats_.queueFull;
    log::get("interaction")->error("event queue full: {}({}) not sent", toString(type), control.id);
    return;
  }
  ++sequence_;
  ++stats_.sent;
}

void Interaction::onSwitch(const SwitchEvent& event) {
  auto log = log::get("interaction");
  if (event.pressed == switchDown_) {
    // Debounced backends never do this; a second edge in the same state must still not double-press.
    ++stats_.duplicateEdges;
    return;
  }
  switchDown_ = event.pressed;
  if (event.pressed) {
    if (hovered_ != nullptr && hovered_->kind == product::Control::Kind::Button) {
      pressed_ = hovered_;
      send(InteractionEvent::Type::ButtonPressed, *pressed_, event.timestamp);
    } else {
      ++stats_.pressesWithoutControl;
      log->info("glove switch pressed with no button enabled{}{}: nothing sent",
                hovered_ != nullptr ? " (pointing at " : "", hovered_ != nullptr ? hovered_->id + ")" : "");
    }
    return;
  }
  if (pressed_ != nullptr) send(InteractionEvent::Type::ButtonReleased, *pressed_, event.timestamp);
  pressed_ = nullptr;
}

void Interaction::onEncoder(const EncoderEvent& event) {
  if (knob_ == nullptr || radPerCount_ == 0) return;
  // Deltas, not the absolute count: a counter that wraps, or a knob that was turned
  // against its end stop, must not make the angle jump.
  if (knob_->endless) {
    knobCounts_ = ((knobCounts_ + event.delta) % rangeCounts_ + rangeCounts_) % rangeCounts_;
  } else {
    knobCounts_ = std::clamp<std::int64_t>(knobCounts_ + event.delta, 0, rangeCounts_);
  }
  const std::int64_t detent = knobCounts_ / knob_->countsPerDetent;
  if (detent == detent_) return;
  detent_ = detent;
  send(InteractionEvent::Type::KnobRotated, *knob_, event.timestamp, knobAngleRad());
}

double Interaction::knobAngleRad() const {
  if (knob_ == nullptr) return 0;
  return knob_->angleMinRad + static_cast<double>(detent_ * knob_->countsPerDetent) * radPerCount_;
}

std::span<const InteractionEvent> Interaction::process(const InteractionInput& input) {
  setHovered(input.hovered);
  for (const SwitchEvent& e : input.switchEvents) onSwitch(e);
  for (const EncoderEvent& e : input.encoderEvents) onEncoder(e);
  drained_.clear();
  InteractionEvent ev;
  while (queue_.tryPop(ev)) drained_.push_back(ev);
  return drained_;
}

}  // namespace imp::interaction
