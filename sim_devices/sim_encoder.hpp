#pragma once
// The tangible knob's encoder, scripted: turns from the scenario's timeline become
// single quadrature transitions spread evenly over each turn. Fault injection drops
// transitions at random (deterministically, from a seed) and disconnects the knob.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hal/encoder.hpp"
#include "hal/encoder_counter.hpp"
#include "hal/registry.hpp"
#include "sim_devices/sim_clock.hpp"
#include "sim_devices/sim_switch.hpp"  // DisconnectWindow

namespace imp::sim {

struct SimEncoderConfig {
  int countsPerRevolution = 96;
  double missedTransitionProbability = 0;
  std::uint32_t seed = 0;
  DisconnectWindow disconnect;
  struct Turn {
    TimestampNs atNs = 0;  // sim ns
    TimestampNs durationNs = 0;
    std::int32_t counts = 0;  // signed: + is clockwise
  };
  std::vector<Turn> turns;
};

// params: the device's rig node; scenario: the scenario's `encoder` section.
Result<SimEncoderConfig> parseSimEncoderConfig(const ParamNode& params, const ParamNode& scenario);

// One event per transition that reaches the counter (delta is always +1 or -1), so
// timestamps are exact whatever the poll rate.
class SimEncoder : public Encoder {
 public:
  SimEncoder(std::string name, SimEncoderConfig config, std::shared_ptr<SimClock> clock);

  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override;
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override;

  EncoderInfo info() const override { return EncoderInfo{config_.countsPerRevolution}; }
  Result<std::size_t> poll(std::vector<EncoderEvent>& out) override;
  std::int64_t count() const override { return counter_.count(); }

  // Transitions the faults swallowed (missed or during a disconnect), for tests and logs.
  std::size_t droppedTransitions() const { return dropped_; }

 private:
  struct Transition {
    TimestampNs simNs = 0;
    std::int32_t step = 0;  // +1 or -1
  };
  std::vector<Transition> timeline();

  Lifecycle lifecycle_;
  SimEncoderConfig config_;
  std::shared_ptr<SimClock> clock_;
  std::size_t dropped_ = 0;
  std::vector<Transition> transitions_;  // those that reach the counter, in time order
  std::size_t next_ = 0;
  EncoderCounter counter_;
};

Result<std::unique_ptr<Encoder>> makeSimEncoder(const DeviceRequest& request);

}  // namespace imp::sim
