#pragma once
// The glove's fingertip switch, scripted: presses come from the scenario's timeline
// (sim seconds), pass through the same SwitchDebouncer as the real backends, and
// can be made to bounce and to vanish for a while (fault injection).
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/registry.hpp"
#include "hal/switch.hpp"
#include "hal/switch_debouncer.hpp"
#include "sim_devices/sim_clock.hpp"

namespace imp::sim {

// `faults: {disconnect_at: T, reconnect_at: T}` (sim seconds), shared by every sim
// input device: while sim time is in [disconnect_at, reconnect_at) the device answers
// Disconnected and what happens at its input is lost. No reconnect_at: gone for good.
struct DisconnectWindow {
  TimestampNs beginNs = std::numeric_limits<TimestampNs>::max();  // sim ns; max = never
  TimestampNs endNs = std::numeric_limits<TimestampNs>::max();

  bool enabled() const { return beginNs != std::numeric_limits<TimestampNs>::max(); }
  bool contains(TimestampNs simNs) const { return simNs >= beginNs && simNs < endNs; }
  std::string describe() const;  // ", disconnect 2.0-3.0 s" or ""
};

// Reads disconnect_at / reconnect_at from a `faults` map (which may be null).
Result<DisconnectWindow> parseDisconnectWindow(const ParamNode& faults);

// What a scripted input's poll checks first: the device runs, and its fault window does not
// hold the sim time `nowNs` (then Disconnected, as the real backends say an unplugged device).
Status checkPollable(const Lifecycle& lifecycle, const DisconnectWindow& window, TimestampNs nowNs);

struct SimSwitchConfig {
  TimestampNs debounceNs = 5'000'000;
  int bounceCount = 0;  // bounces per edge; each is an away-and-back pair of raw edges
  TimestampNs bounceIntervalNs = 1'000'000;
  DisconnectWindow disconnect;
  struct Press {
    TimestampNs atNs = 0;  // sim ns
    TimestampNs holdNs = 0;
  };
  std::vector<Press> presses;
};

// params: the device's rig node; scenario: the scenario's `switch` section.
Result<SimSwitchConfig> parseSimSwitchConfig(const ParamNode& params, const ParamNode& scenario);

class SimSwitch : public Switch {
 public:
  SimSwitch(std::string name, SimSwitchConfig config, std::shared_ptr<SimClock> clock);

  DeviceState state() const override { return lifecycle_.state(); }
  Status start() override;
  Status stop() override { return lifecycle_.toStopped(); }
  std::string describe() const override;

  SwitchInfo info() const override { return SwitchInfo{config_.debounceNs}; }
  Result<std::size_t> poll(std::vector<SwitchEvent>& out) override;
  bool pressed() const override { return debouncer_.pressed(); }
  std::optional<std::uint64_t> ignoredEdges() const override { return debouncer_.ignoredEdges(); }

 private:
  struct RawEdge {
    TimestampNs simNs = 0;
    bool pressed = false;
  };
  static std::vector<RawEdge> rawTimeline(const SimSwitchConfig& config);
  static void appendEdge(std::vector<RawEdge>& edges, TimestampNs t, bool level,
                         const SimSwitchConfig& config);
  static std::vector<RawEdge> applyDisconnect(const std::vector<RawEdge>& edges,
                                              const DisconnectWindow& window);
  std::size_t publish(std::optional<SwitchEvent> event, std::vector<SwitchEvent>& out);

  Lifecycle lifecycle_;
  SimSwitchConfig config_;
  std::shared_ptr<SimClock> clock_;
  std::vector<RawEdge> edges_;  // what the contact does, minus what a disconnect hides
  std::size_t nextEdge_ = 0;
  SwitchDebouncer debouncer_;
};

Result<std::unique_ptr<Switch>> makeSimSwitch(const DeviceRequest& request);

}  // namespace imp::sim
