#pragma once
// Between the interaction stage and the product's behaviour model, and from the
// model back to the picture: the frame's user events go to the model by the
// prototype's event names (a press adds 1, the knob sets its angle in degrees); the
// model's latest state is read once per frame, whole, never waited for, and mapped
// onto the prototype's output elements (LCD cells, LEDs, knob angle) for the
// compositor. Without a model the outputs stay blank.
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "runtime/behavior/behavior.hpp"
#include "runtime/core/product/prototype.hpp"
#include "runtime/interaction/interaction.hpp"
#include "runtime/render/output_state.hpp"

namespace imp::pipeline {

struct StateInput {
  std::span<const interaction::InteractionEvent> events;
  double timeS = 0;  // on the camera's clock since the first frame: clocks the flashing LEDs
};

struct StateOutput {
  const std::string* line = nullptr;  // the model's LCD as text ("ON 01:30"); empty without a model
  const render::OutputState* outputs = nullptr;
  std::size_t refused = 0;  // events this frame the model took no such event for, or whose queue was full
  const interaction::InteractionEvent* firstRefused = nullptr;
};

class StateStage {
 public:
  // `model` may be null (no behaviour); `prototype` null: nothing to map outputs onto.
  StateStage(std::shared_ptr<behavior::Behavior> model, const product::Prototype* prototype);
  StateOutput process(const StateInput& input);

  std::uint64_t sent() const { return sent_; }
  bool hasModel() const { return model_ != nullptr; }
  // The model's latest state as this frame read it; null before its first step.
  const behavior::StateSnapshot* snapshot() const { return model_ && state_.step != 0 ? &state_ : nullptr; }
  // The output elements' state variables the model does not publish (drawn blank).
  const std::vector<std::string>& missingOutputs() const;

 private:
  bool forward(const interaction::InteractionEvent& event);
  void refreshLine();
  double value(int index) const;

  std::shared_ptr<behavior::Behavior> model_;
  std::optional<render::OutputMapper> mapper_;
  render::OutputState outputs_;
  behavior::StateSnapshot state_;
  std::string line_;
  int md_ = -1, mu_ = -1, sd_ = -1, su_ = -1, mode_ = -1;
  std::uint64_t sent_ = 0;
};

}  // namespace imp::pipeline
