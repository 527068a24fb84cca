#pragma once
// A fixed ring of timing samples (servo periods, physics step times) that one loop
// thread fills every tick without allocating: its storage is made before the loop
// starts, and the oldest sample is overwritten when it is full. Read after the loop
// has stopped (or from the loop's own thread).
#include <cstdint>
#include <vector>

namespace imp::haptics {

class SampleRing {
 public:
  explicit SampleRing(std::size_t capacity = 0) : samples_(capacity) {}

  void push(float value) {
    if (samples_.empty()) return;
    samples_[next_] = value;
    next_ = next_ + 1 == samples_.size() ? 0 : next_ + 1;
    ++total_;
  }
  std::uint64_t total() const { return total_; }  // every push, kept or overwritten
  // The samples kept, oldest first.
  std::vector<double> values() const {
    const std::size_t kept = total_ < samples_.size() ? static_cast<std::size_t>(total_) : samples_.size();
    std::vector<double> out;
    out.reserve(kept);
    const std::size_t first = kept < samples_.size() ? 0 : next_;
    for (std::size_t i = 0; i < kept; ++i) out.push_back(samples_[(first + i) % samples_.size()]);
    return out;
  }

 private:
  std::vector<float> samples_;
  std::size_t next_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace imp::haptics
