#pragma once
// The prototype config's `behavior:` section: which model runs the product and how the MR
// side's event and state names map onto the model's variables.
//
//   behavior:
//     kind: fmu                  # fmu: run the FMU here; tcp: a live model (Simulink) connects to us
//     fmu: hot_mixer.fmu         # relative: next to the config file, then $IMP_FMU_PATH, then the build's fmus/
//                                #   (with kind tcp: optional, the model `imp sim-peer` plays)
//     tcp: {bind: 127.0.0.1, port: 25000, format: raw|jsonl, element: double, byte_order: big,
//           seq_element: false, queue: 256}   # byte_order is required for raw frames
//                                #   (Simulink's TCP/IP blocks default to big-endian)
//     step: 0.01                 # communication step [s], real time
//     catch_up_steps: 10         # steps run back to back when late; beyond that real time is dropped
//     events:                    # event name -> variable; `add` adds the event's value (press counters),
//       power: power             #   `set` sets it (knob angle). A bare name means add for Integer inputs,
//       speed: {variable: knob_angle, mode: set}   # set for any other type.
//       timer_knob: {variable: knob, mode: detents, per_detent_deg: 15, wrap_deg: 360}
//                                #   `detents`: the interaction stage sends a knob's angle [deg] and the
//                                #   model wants a signed detent counter (the oven's timer knob): each
//                                #   event adds the detents the angle moved since the last one. The angle
//                                #   starts at range's min (default 0); wrap_deg (an endless knob: 360)
//                                #   takes the short way round, so 345 -> 0 is one detent on, not 23 back.
//                                #   per_detent_deg = 360 * counts_per_detent / the encoder's counts per rev.
//     states:                    # state name -> variable (optional: default = every output, own name)
//       OR: OR
//       md: {variable: md, type: integer, range: [-1, 9]}   # what a value may be: the link checks
//                                #   each state frame against it, and refuses an element type
//                                #   that cannot carry the range (type: real|integer|boolean,
//                                #   range: [min, max], unit: a label for `imp behavior layout`)
#include <optional>
#include <string>
#include <vector>

#include "hal/param_tree.hpp"
#include "runtime/core/raw_format.hpp"

namespace imp::behavior {

enum class EventMode { Auto, Add, Set, Detents };

// What a bound value may be, where the config says: the TCP link checks state frames
// against it and element types for whether they can carry it.
enum class ValueType { Unspecified, Real, Integer, Boolean };
const char* toString(ValueType t);

struct ValueDeclaration {
  ValueType type = ValueType::Unspecified;
  std::optional<double> min, max;
  std::string unit;
};

struct EventBinding {
  std::string event, variable;
  EventMode mode = EventMode::Auto;
  ValueDeclaration value;
  std::string where;  // "file:line: prototype.behavior.events.power", for errors found against the FMU
  double perDetentDeg = 0;  // mode detents only
  double wrapDeg = 0;       // mode detents: 0 = the angle does not wrap
};

// Mode detents: knob angles in, the detents each one moved out. Rounds the whole angle
// turned, not each step, so a per_detent_deg slightly off the encoder's does not drift.
class DetentCounter {
 public:
  DetentCounter() = default;
  explicit DetentCounter(const EventBinding& binding);
  // The detents (signed) from the previous angle to `angleDeg`.
  double delta(double angleDeg);

 private:
  double perDetentDeg_ = 1, wrapDeg_ = 0, lastDeg_ = 0, turnedDeg_ = 0;
  long long count_ = 0;
};

struct StateBinding {
  std::string state, variable;
  ValueDeclaration value;
  std::string where;
};

// The TCP link. The runtime is the server (Simulink's TCP/IP blocks are clients). Raw frames:
// events out = one element per event (config order), states in = one per state; with
// seq_element an extra last element carries the newest event's sequence number, which the peer
// echoes in its state frames so the runtime knows which events a state reflects.
enum class WireFormat { Raw, JsonLines };

struct TcpConfig {
  std::string bind = "127.0.0.1";  // loopback unless configured
  int port = 25000;                // 0: any free port (tests)
  WireFormat format = WireFormat::Raw;  // raw (Simulink) or jsonl (json_lines.hpp; always carries seq)
  RawFormat raw;
  bool seqElement = false;
  int queue = 256;  // events held while disconnected; overflow drops the oldest, counted
  std::string where;
};

// A fault injected into the model's step (`inject_fault: {step: error|discard|crash, at_s: T}`),
// for `imp bench faults` and tests: from model time `at_s` on, fmi2DoStep is not called but
// returns fmi2Error or fmi2Discard, or crashes (SIGSEGV) inside the host's guarded call.
struct InjectedStepFault {
  enum class Kind { None, Error, Discard, Crash } kind = Kind::None;
  double atS = 0;
};
const char* toString(InjectedStepFault::Kind kind);

struct BehaviorConfig {
  std::string kind = "fmu";
  std::string fmuPath;  // resolved to an existing file (may be empty with kind tcp)
  std::string where;    // of the section
  double step = 0.01;
  int catchUpSteps = 10;
  std::vector<EventBinding> events;
  std::vector<StateBinding> states;  // empty: every output under its own name (fmu only)
  TcpConfig tcp;
  InjectedStepFault fault;  // fmu only; none unless configured
};

// `section` is the `behavior:` map; relative FMU paths resolve against its file.
Result<BehaviorConfig> parseBehaviorConfig(const ParamNode& section);

// Where a relative FMU path is looked for, in order (for messages and `imp fmu` too).
std::vector<std::string> fmuSearchDirs(const std::string& configFile);
Result<std::string> resolveFmuPath(const std::string& path, const std::string& configFile);

}  // namespace imp::behavior
