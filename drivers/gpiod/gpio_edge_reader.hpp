#pragma once
// The input reader of a GPIO device (DESIGN: threads): a thread that empties the
// kernel's line FIFOs as edges arrive, merges the lines by timestamp and hands the
// edges to the device's poll() through a single-producer/single-consumer queue. The
// kernel keeps 16 events per line and drops the rest silently (gpiolib-cdev.c:
// lineevent_state's kfifo of 16; lineevent_irq_thread only pr_debug()s "event FIFO is
// full - event dropped"), which a read once per frame (30 Hz) overruns with a fast knob
// or a bouncing switch; the thread reads within a few milliseconds of each edge.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "drivers/gpiod/gpio_edge_merger.hpp"
#include "drivers/gpiod/gpio_lines.hpp"
#include "runtime/core/spsc_queue.hpp"

namespace imp::drivers {

class GpioEdgeReader {
 public:
  // `waitNs`: how long one wait for an edge lasts, which bounds how late a held-back
  // edge is handed on and how long stop() takes.
  explicit GpioEdgeReader(std::unique_ptr<GpioLines> lines, TimestampNs waitNs = 2'000'000);
  ~GpioEdgeReader();
  GpioEdgeReader(const GpioEdgeReader&) = delete;
  GpioEdgeReader& operator=(const GpioEdgeReader&) = delete;

  void start();
  void stop();
  // Appends the edges read since the last call, oldest first; the reader's error once it
  // stopped on one (the chip went away).
  Status take(std::vector<GpioEdge>& out);
  // Edges the queue to poll() had no room for (poll() not called for a long time).
  std::uint64_t queueOverflows() const { return overflows_.load(std::memory_order_relaxed); }
  const GpioLines& lines() const { return *lines_; }

 private:
  void run();

  std::unique_ptr<GpioLines> lines_;
  TimestampNs waitNs_;
  GpioEdgeMerger merger_;
  SpscQueue<GpioEdge> queue_{4096};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> overflows_{0};
  std::thread thread_;
  std::mutex errorMutex_;
  std::optional<Error> error_;
};

}  // namespace imp::drivers
