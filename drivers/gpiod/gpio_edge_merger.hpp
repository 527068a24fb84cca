#pragma once
// Puts the edges of several lines back into the order they happened in. The kernel
// queues each line's edges in that line's own FIFO (gpiolib-cdev.c), read one line after
// the other; decoding line A's edges before line B's turns a clockwise quadrature cycle
// into steps backwards. So the edges of every read are merged by their kernel
// timestamps, and those stamped after the read's completeUntil wait for the next read:
// an edge of the other line stamped before them may still be on its way into its FIFO.
// Pure logic, tested with a fake that queues edges as the kernel does.
#include <algorithm>
#include <vector>

#include "drivers/gpiod/gpio_lines.hpp"

namespace imp::drivers {

class GpioEdgeMerger {
 public:
  // Takes one read (its edges and completeUntil) and appends to `out`, oldest first,
  // every edge it can order now.
  void add(const std::vector<GpioEdge>& edges, TimestampNs completeUntil, std::vector<GpioEdge>& out) {
    pending_.insert(pending_.end(), edges.begin(), edges.end());
    // Stable: two edges of one line keep their FIFO order even with equal stamps.
    std::stable_sort(pending_.begin(), pending_.end(),
                     [](const GpioEdge& a, const GpioEdge& b) { return a.timestamp < b.timestamp; });
    auto firstLater = std::find_if(pending_.begin(), pending_.end(),
                                   [&](const GpioEdge& e) { return e.timestamp > completeUntil; });
    out.insert(out.end(), pending_.begin(), firstLater);
    pending_.erase(pending_.begin(), firstLater);
  }

  std::size_t held() const { return pending_.size(); }

 private:
  std::vector<GpioEdge> pending_;  // read, but not yet known to be in order
};

}  // namespace imp::drivers
