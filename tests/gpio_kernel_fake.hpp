#pragma once
// A gpiochip's requested lines as the kernel's v1 line-event ABI (the one libgpiod 1.6
// uses) keeps their edges, for the gpiod driver's tests. Each behaviour is the kernel's:
// - one event FIFO per line, read on its own (gpiolib-cdev.c: struct lineevent_state
//   holds DECLARE_KFIFO(events, struct gpioevent_data, 16); lineevent_read drains one
//   line's), so a read hands back line after line, not the edges in time order;
// - a full FIFO drops the new event, said only by pr_debug_ratelimited("event FIFO is
//   full - event dropped") (lineevent_irq_thread); no sequence number shows the gap;
// - the stamp is taken in the hard IRQ handler (lineevent_irq_handler: le->timestamp =
//   ktime_get_ns()) and the event queued later by the IRQ thread, so an edge can be
//   queued after a later-stamped edge of the other line;
// - with both edges requested the event is rising or falling by the level the IRQ thread
//   reads when it queues it (gpiod_get_value_cansleep in lineevent_irq_thread), not by
//   the edge itself.
// Time is the fake's own `now`, in CLOCK_MONOTONIC nanoseconds (kernel >= 5.7).
#include <algorithm>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "drivers/gpiod/gpio_lines.hpp"

namespace imp::testing {

class KernelGpioLines final : public drivers::GpioLines {
 public:
  static constexpr std::size_t kFifoSize = 16;  // gpiolib-cdev.c: DECLARE_KFIFO(events, ..., 16)

  // `queueLatencyNs`: how long after its stamp an edge is queued; `readNs`: how long one
  // line's read takes (the next line is read that much later); `allowanceNs`: what the
  // driver's seam subtracts from the read's start for completeUntil.
  KernelGpioLines(std::vector<bool> levels, TimestampNs allowanceNs, TimestampNs readNs = 0)
      : initial_(std::move(levels)), fifo_(initial_.size()), allowanceNs_(allowanceNs), readNs_(readNs) {}

  // An edge of `line` at `stamp`, queued `queueLatencyNs` later.
  void edge(int line, TimestampNs stamp, TimestampNs queueLatencyNs = 0) {
    std::lock_guard lock(mutex_);
    physical_.push_back({stamp, line});
    toQueue_.push_back({stamp + queueLatencyNs, stamp, line});
    std::sort(physical_.begin(), physical_.end());
  }
  void setNow(TimestampNs t) {
    std::lock_guard lock(mutex_);
    now_ = t;
  }
  void unplug() {
    std::lock_guard lock(mutex_);
    unplugged_ = true;
  }
  std::uint64_t dropped() const { return dropped_; }

  Result<std::vector<bool>> levels() override {
    std::lock_guard lock(mutex_);
    return levelAt(now_);
  }
  Result<bool> waitEdges(TimestampNs) override {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    return true;
  }
  Result<drivers::GpioRead> readEdges(std::vector<drivers::GpioEdge>& out) override {
    std::lock_guard lock(mutex_);
    if (unplugged_) return fail(ErrorCode::Disconnected, "fake chip: gone");
    if (clockFromHost) now_ = monotonicNowNs();
    drivers::GpioRead read{0, now_ - allowanceNs_};
    TimestampNs t = now_;
    for (std::size_t line = 0; line < fifo_.size(); ++line, t += readNs_) {
      queueUntil(t);
      for (const drivers::GpioEdge& e : fifo_[line]) out.push_back(e), ++read.edges;
      fifo_[line].clear();
    }
    now_ = t;
    return read;
  }
  std::string describe() const override { return "fake gpiochip"; }

  bool clockFromHost = false;  // the threaded tests: `now` is the real monotonic clock

 private:
  struct Pending {
    TimestampNs queueAt, stamp;
    int line;
  };
  std::vector<bool> levelAt(TimestampNs t) const {
    std::vector<bool> l = initial_;
    for (const auto& [stamp, line] : physical_)
      if (stamp <= t) l[static_cast<std::size_t>(line)] = !l[static_cast<std::size_t>(line)];
    return l;
  }
  // The IRQ thread's work up to `t`: each edge queued with the level it reads then.
  void queueUntil(TimestampNs t) {
    std::stable_sort(toQueue_.begin(), toQueue_.end(), [](const Pending& a, const Pending& b) { return a.queueAt < b.queueAt; });
    auto end = std::find_if(toQueue_.begin(), toQueue_.end(), [&](const Pending& p) { return p.queueAt > t; });
    for (auto it = toQueue_.begin(); it != end; ++it) {
      auto& fifo = fifo_[static_cast<std::size_t>(it->line)];
      if (fifo.size() == kFifoSize) {
        ++dropped_;
        continue;
      }
      fifo.push_back({it->stamp, it->line, levelAt(it->queueAt)[static_cast<std::size_t>(it->line)]});
    }
    toQueue_.erase(toQueue_.begin(), end);
  }

  std::mutex mutex_;
  std::vector<bool> initial_;
  std::vector<std::deque<drivers::GpioEdge>> fifo_;
  std::vector<std::pair<TimestampNs, int>> physical_;  // the lines as they really moved
  std::vector<Pending> toQueue_;
  TimestampNs allowanceNs_, readNs_;
  TimestampNs now_ = 0;
  std::uint64_t dropped_ = 0;
  bool unplugged_ = false;
};

}  // namespace imp::testing
