#include "drivers/v4l2/stereo_pairer.hpp"

namespace imp::drivers {

PairResult StereoPairer::offer(const PairCandidate& c) {
  PairResult out;
  auto& mine = pending_[c.eye & 1];
  auto& other = pending_[(c.eye & 1) ^ 1];
  if (mine) out.unpaired.push_back(*mine), mine.reset();  // superseded by a newer frame of this eye
  if (other) {
    const TimestampNs gap = c.timestamp - other->timestamp;
    if (gap <= toleranceNs_ && -gap <= toleranceNs_) {
      out.pair = c.eye == 0 ? std::pair{c, *other} : std::pair{*other, c};
      other.reset();
      unpaired_ += out.unpaired.size();
      return out;
    }
    if (other->timestamp < c.timestamp) out.unpaired.push_back(*other), other.reset();
  }
  mine = c;
  unpaired_ += out.unpaired.size();
  return out;
}

std::vector<PairCandidate> StereoPairer::drain() {
  std::vector<PairCandidate> out;
  for (auto& p : pending_)
    if (p) out.push_back(*p), p.reset();
  return out;
}

}  // namespace imp::drivers
