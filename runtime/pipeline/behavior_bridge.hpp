#pragma once
// Between the interaction stage and the product's behaviour model: user events go
// to the model by the prototype's event names (a press adds 1, the knob sets its
// angle in degrees); the model's latest state is read once per frame, whole.
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/interaction/interaction.hpp"

namespace imp::pipeline {

class BehaviorBridge {
 public:
  explicit BehaviorBridge(behavior::Behavior& model);

  // Sends a press or knob event; releases are not model events. False when the
  // model has no such event (logged by the caller) or its queue refused it.
  bool forward(const interaction::InteractionEvent& event);
  // Reads the newest whole state; returns the LCD line for the overlay ("ON 01:30").
  const std::string& refresh();
  const behavior::StateSnapshot& state() const { return state_; }
  std::uint64_t sent() const { return sent_; }

 private:
  double value(int index) const;
  behavior::Behavior& model_;
  behavior::StateSnapshot state_;
  std::string line_;
  int md_, mu_, sd_, su_, mode_;
  std::uint64_t sent_ = 0;
};

}  // namespace imp::pipeline
