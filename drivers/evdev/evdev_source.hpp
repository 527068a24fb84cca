#pragma once
// The seam between the evdev switch/knob logic and libevdev: one input device's events,
// read the way libevdev_next_event() hands them out. libevdev_source.cpp is the real
// one (the only code that includes libevdev); tests use a fake that feeds EV_REL,
// EV_KEY and EV_SYN events as the kernel queues them.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

// struct input_event (linux/input.h), its time already in nanoseconds.
struct InputEvent {
  TimestampNs timestamp = 0;  // CLOCK_MONOTONIC: the source sets it with EVIOCSCLOCKID
  std::uint16_t type = 0, code = 0;
  std::int32_t value = 0;
};

// libevdev_next_event()'s flags and results: Normal/Sync are LIBEVDEV_READ_FLAG_NORMAL
// and _SYNC; Success, Sync and Again are LIBEVDEV_READ_STATUS_SUCCESS, _SYNC and -EAGAIN.
enum class EvdevMode { Normal, Sync };
enum class EvdevRead { Success, Sync, Again };

class EvdevSource {
 public:
  virtual ~EvdevSource() = default;
  // The next event without blocking. Disconnected while the device is unplugged; the
  // source reopens it on a later call and then reports a SYN_DROPPED, since the
  // device's state may have changed while it was away.
  virtual Result<EvdevRead> next(EvdevMode mode, InputEvent& event) = 0;
  virtual std::string describe() const = 0;
};

// Which device: a stable path (/dev/input/by-id/...-event-...), or the first
// /dev/input/event* whose name and/or USB ids match.
struct EvdevSpec {
  std::string path;
  std::string name;  // the kernel's device name (EVIOCGNAME), e.g. "Griffin PowerMate"
  int vendorId = -1, productId = -1;
  bool grab = false;  // EVIOCGRAB: no other reader (a desktop) gets its events
};

// What a node says it is, to match it against a spec.
struct EvdevIdentity {
  std::string path, name;
  int vendorId = 0, productId = 0;
};
bool evdevMatches(const EvdevIdentity& node, const EvdevSpec& spec);
std::string describeSpec(const EvdevSpec& spec);

// An event code by its linux/input-event-codes.h name ("BTN_0", "REL_DIAL") for an
// event type (EV_KEY, EV_REL); nothing for an unknown name.
std::optional<std::uint16_t> evdevCodeFromName(std::uint16_t type, const std::string& name);

Result<std::unique_ptr<EvdevSource>> openLibevdevSource(const EvdevSpec& spec);

}  // namespace imp::drivers
