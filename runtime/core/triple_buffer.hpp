#pragma once
// Latest-value slot between one writer thread and one reader thread: the reader always sees a
// whole value that the writer published, never a half-written one, and neither side waits.
#include <atomic>
#include <cstdint>

namespace imp {

template <class T>
class TripleBuffer {
 public:
  // Sizes every slot alike (e.g. a snapshot's value vector) so publishing never allocates.
  void reset(const T& value) {
    for (T& slot : slots_) slot = value;
    back_ = 0;
    front_ = 2;
    middle_.store(1, std::memory_order_release);
  }

  // Writer side: fill back(), then publish() it.
  T& back() { return slots_[back_]; }
  void publish() { back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }

  // Reader side: refresh() takes the newest published value, if any; front() is then stable
  // until the next refresh() on this same reader thread.
  bool refresh() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  T slots_[3];
  std::uint8_t back_ = 0, front_ = 2;
  std::atomic<std::uint8_t> middle_{1};
};

}  // namespace imp
