#pragma once
// The part every device shares: a name, the lifecycle, a one-line description.
#include <string>

#include "hal/lifecycle.hpp"
#include "hal/result.hpp"

namespace imp {

class Device {
 public:
  virtual ~Device() = default;
  virtual DeviceState state() const = 0;
  virtual Status start() = 0;
  virtual Status stop() = 0;
  // One human line for `imp devices`: backend, mode, what it is attached to.
  virtual std::string describe() const = 0;
};

}  // namespace imp
