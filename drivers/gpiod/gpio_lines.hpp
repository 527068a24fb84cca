#pragma once
// The seam between the GPIO switch/encoder logic and libgpiod: requested lines
// that report both edges. libgpiod 1.6 (Debian 12) implements it in
// libgpiod_lines.cpp; a 2.x backend would be another implementation; tests use a fake.
#include <memory>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

struct GpioEdge {
  TimestampNs timestamp = 0;  // CLOCK_MONOTONIC (the kernel's line-event clock)
  int line = 0;               // index into the requested lines
  bool high = false;          // the level after the edge (after active-low inversion)
};

class GpioLines {
 public:
  virtual ~GpioLines() = default;
  // Current levels of the requested lines, in request order.
  virtual Result<std::vector<bool>> levels() = 0;
  // Appends the edges that are waiting (does not block).
  virtual Result<std::size_t> readEdges(std::vector<GpioEdge>& out) = 0;
  virtual std::string describe() const = 0;
};

struct GpioRequest {
  std::string chip;            // "gpiochip0", "/dev/gpiochip0" or a label
  std::vector<unsigned> offsets;
  bool activeLow = false;
  bool pullUp = false;
  std::string consumer = "imp";
};

// Opens the lines with libgpiod 1.6, both-edge events requested.
Result<std::unique_ptr<GpioLines>> openLibgpiodLines(const GpioRequest& request);

}  // namespace imp::drivers
