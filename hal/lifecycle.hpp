#pragma once
// Every device walks configured -> running -> stopped (and may be started again).
// An out-of-state call returns an error that names the state, never crashes
// (the shape of libcamera's Camera state machine).
#include <string>

#include "hal/result.hpp"

namespace imp {

enum class DeviceState { Configured, Running, Stopped };

const char* toString(DeviceState s);

class Lifecycle {
 public:
  explicit Lifecycle(std::string deviceName) : name_(std::move(deviceName)) {}

  DeviceState state() const { return state_; }
  const std::string& name() const { return name_; }

  // Checks that `operation` is allowed in the current state.
  Status require(DeviceState needed, const char* operation) const;
  Status requireNot(DeviceState forbidden, const char* operation) const;

  Status toRunning();  // from configured or stopped
  Status toStopped();  // from running

 private:
  std::string name_;
  DeviceState state_ = DeviceState::Configured;
};

}  // namespace imp
