#pragma once
// The seam between the GPIO switch/encoder logic and libgpiod: requested lines
// that report both edges. libgpiod 1.6 (Debian 12) implements it in
// libgpiod_lines.cpp; tests use a fake that queues edges as the kernel does.
//
// What the kernel gives (gpiolib-cdev.c, the v1 line-event ABI libgpiod 1.6 uses):
// one event FIFO per requested line (struct lineevent_state: DECLARE_KFIFO(events, ...,
// 16)), each read on its own fd, so edges of two lines come back line by line and only
// their timestamps say in which order they happened.
#include <memory>
#include <string>
#include <vector>

#include "hal/clock.hpp"
#include "hal/result.hpp"

namespace imp::drivers {

struct GpioEdge {
  TimestampNs timestamp = 0;  // CLOCK_MONOTONIC (converted where the kernel stamps realtime)
  int line = 0;               // index into the requested lines
  bool high = false;          // the level after the edge (after active-low inversion)
};

// What one read of every line's FIFO brought.
struct GpioRead {
  std::size_t edges = 0;
  // Every edge stamped at or before this time is in this read or an earlier one. The
  // lines are read one after the other, each FIFO holding what was queued by the time
  // it is read, so only the moment before the first line's read (less the time the
  // kernel may take to queue a stamped edge) bounds them all.
  TimestampNs completeUntil = 0;
};

class GpioLines {
 public:
  virtual ~GpioLines() = default;
  // Current levels of the requested lines, in request order.
  virtual Result<std::vector<bool>> levels() = 0;
  // Waits until an edge is queued on any line or `timeoutNs` passes; true when one is.
  virtual Result<bool> waitEdges(TimestampNs timeoutNs) = 0;
  // Appends the queued edges of each line in turn, in each line's order, not merged
  // (does not block).
  virtual Result<GpioRead> readEdges(std::vector<GpioEdge>& out) = 0;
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
