#pragma once
// Pairs left and right frames of two free-running USB cameras by nearest
// timestamps within a tolerance. It holds at most one frame per eye: a frame that
// cannot be paired (the other eye's is too far in time, or a newer frame of the
// same eye arrives) is given back as unpaired, counted, and its buffer requeued.
#include <cstdint>
#include <optional>
#include <vector>

#include "hal/clock.hpp"

namespace imp::drivers {

struct PairCandidate {
  int eye = 0;  // 0 left, 1 right
  int index = -1;
  TimestampNs timestamp = 0;
};

struct PairResult {
  std::optional<std::pair<PairCandidate, PairCandidate>> pair;  // left, right
  std::vector<PairCandidate> unpaired;
};

class StereoPairer {
 public:
  explicit StereoPairer(TimestampNs toleranceNs) : toleranceNs_(toleranceNs) {}

  PairResult offer(const PairCandidate& c);
  std::uint64_t unpairedCount() const { return unpaired_; }
  // Frames still held (to requeue when streaming stops).
  std::vector<PairCandidate> drain();

 private:
  TimestampNs toleranceNs_;
  std::optional<PairCandidate> pending_[2];
  std::uint64_t unpaired_ = 0;
};

}  // namespace imp::drivers
