#pragma once
// The two eyes' work of one frame on two cores: the left eye's on the caller's thread,
// the right eye's on a thread the pair keeps - unless that thread has not started it by
// the time the left eye is done (its core busy, or a sleeping virtual CPU slow to wake),
// and then the caller does it too. So a frame is never later than one core would make
// it, and on a machine with a spare core that part of the frame's latency halves.
// The eyes of a frame are independent (own image, own buffers). A pair built with
// `parallel` false runs both on the caller's thread, one after the other.
#include <atomic>
#include <cstdint>
#include <semaphore>
#include <thread>

namespace imp {

class EyePair {
 public:
  explicit EyePair(bool parallel = true) {
    if (parallel) worker_ = std::thread([this] { serve(); });
  }
  ~EyePair() {
    if (!worker_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    wake_.release();
    worker_.join();
  }
  EyePair(const EyePair&) = delete;
  EyePair& operator=(const EyePair&) = delete;

  bool parallel() const { return worker_.joinable(); }
  // Frames whose right eye the worker did (the rest the caller took back).
  std::uint64_t rightEyesOnWorker() const { return onWorker_.load(std::memory_order_relaxed); }

  // work(0) and work(1); returns when both are done, and what they wrote is then
  // visible to the caller. `work` must not throw.
  template <class Work>
  void run(Work& work) {
    if (!parallel()) {
      work(0), work(1);
      return;
    }
    job_ = [](void* w, int eye) { (*static_cast<Work*>(w))(eye); };
    context_ = &work;
    state_.store(kPosted, std::memory_order_release);  // publishes job_ and context_
    wake_.release();
    work(0);
    int posted = kPosted;
    if (state_.compare_exchange_strong(posted, kCaller, std::memory_order_acq_rel)) {
      work(1);  // the worker had not started it: no waiting for its wake-up
      return;
    }
    done_.acquire();  // the worker's writes happen-before this
  }

 private:
  static constexpr int kIdle = 0, kPosted = 1, kWorker = 2, kCaller = 3;

  // A wake-up may be left over from a frame the caller finished alone: then the claim
  // finds no posted eye (or the next frame's, which is as good) and the worker sleeps again.
  void serve() {
    for (;;) {
      wake_.acquire();
      if (stop_.load(std::memory_order_acquire)) return;
      int posted = kPosted;
      if (!state_.compare_exchange_strong(posted, kWorker, std::memory_order_acq_rel)) continue;
      job_(context_, 1);
      onWorker_.fetch_add(1, std::memory_order_relaxed);
      done_.release();
    }
  }

  void (*job_)(void*, int) = nullptr;
  void* context_ = nullptr;
  std::atomic<int> state_{kIdle};
  std::atomic<std::uint64_t> onWorker_{0};
  std::counting_semaphore<> wake_{0}, done_{0};
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace imp
