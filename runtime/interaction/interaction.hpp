#pragma once
// From what the participant does to the events the behaviour model receives
// (dissertation 4.2.5, 4.3.2): a glove-switch press while the ray enables a button
// is button_pressed(id), its release button_released(id); the tangible knob's
// encoder gives knob_rotated(id, angle). Events are timestamped (the input's own
// monotonic time), numbered from 1 without gaps, and queued for the behaviour link.
// A press with no enabled button is logged, not sent.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hal/encoder.hpp"
#include "hal/switch.hpp"
#include "runtime/core/spsc_queue.hpp"
#include "runtime/core/product/prototype.hpp"

namespace imp::interaction {

struct InteractionEvent {
  enum class Type : std::uint8_t { ButtonPressed, ButtonReleased, KnobRotated };
  Type type = Type::ButtonPressed;
  std::array<char, 32> control{};  // id, NUL-terminated: the event owns no heap memory
  double angleRad = 0;             // knob_rotated: the knob's angle after the turn
  TimestampNs timestamp = 0;
  std::uint64_t sequence = 0;      // from 1, no gaps

  std::string_view id() const { return std::string_view(control.data()); }
};
const char* toString(InteractionEvent::Type type);

struct InteractionStats {
  std::uint64_t sent = 0;
  std::uint64_t pressesWithoutControl = 0;  // logged, not sent
  std::uint64_t duplicateEdges = 0;         // a press while pressed, a release while open
  std::uint64_t queueFull = 0;              // events the consumer did not drain in time (logged)
};

// One frame's input to the stage: what the fingertip ray hovers (null: none, or a frame
// the hand stage could not see - no press may go to a stale control) and the glove
// switch's and knob's events since the last frame.
struct InteractionInput {
  const product::Control* hovered = nullptr;
  std::span<const SwitchEvent> switchEvents;
  std::span<const EncoderEvent> encoderEvents;
};

class Interaction {
 public:
  // countsPerRevolution: the encoder's; the first knob of the model is the tangible one.
  Interaction(const product::Prototype& model, int countsPerRevolution, std::size_t queueCapacity = 1024);

  // The control the fingertip ray hits in this frame (null: none). Only buttons enable a press.
  void setHovered(const product::Control* control) { hovered_ = control; }
  const product::Control* hovered() const { return hovered_; }
  void onSwitch(const SwitchEvent& event);
  void onEncoder(const EncoderEvent& event);

  // The stage's shape: the frame's hover and input events in, the events they make out
  // (valid until the next call), in order.
  std::span<const InteractionEvent> process(const InteractionInput& input);

  // Where onSwitch/onEncoder put their events (process() drains it).
  SpscQueue<InteractionEvent>& events() { return queue_; }
  const InteractionStats& stats() const { return stats_; }
  double knobAngleRad() const;

 private:
  void send(InteractionEvent::Type type, const product::Control& control, TimestampNs t, double angle = 0);

  const product::Control* knob_ = nullptr;
  const product::Control* hovered_ = nullptr;
  const product::Control* pressed_ = nullptr;  // the button a press went to: its release goes there too
  bool switchDown_ = false;
  double radPerCount_ = 0;
  std::int64_t knobCounts_ = 0;  // from the range's start: clamped to the range, or wrapped if endless
  std::int64_t rangeCounts_ = 0;  // counts in the range (endless: per revolution)
  std::int64_t detent_ = 0;
  std::uint64_t sequence_ = 0;
  InteractionStats stats_;
  SpscQueue<InteractionEvent> queue_;
  std::vector<InteractionEvent> drained_;
};

}  // namespace imp::interaction
