#pragma once
// What `bench soak` reads of the process while its loop runs (issue 29: sampled after the
// loop's teardown, the hand stage's table freed and the workers joined, the growth came out
// about 2 MiB low): resident memory, descriptors and threads every few frames after the
// warm-up, and the straight line through them - a leak shows as a slope whatever the
// allocator's steps, a step as growth without one.
#include <cstdint>
#include <optional>
#include <vector>

namespace imp::bench {

// The process now, from /proc/self (statm, fd/, status).
struct Footprint {
  double rssMb = 0;
  long fds = 0, threads = 0;
};
Footprint processFootprint();

struct FootprintSample {
  std::uint64_t frame = 0;
  Footprint at;
};

class SoakSamples {
 public:
  void add(std::uint64_t frame, const Footprint& f) { samples_.push_back({frame, f}); }
  const std::vector<FootprintSample>& samples() const { return samples_; }

  // The last sample against the first (the one after the warm-up); zeros before two.
  Footprint growth() const;
  // The least-squares slope of resident memory over the frames, in MB per 100k frames;
  // nullopt before two samples.
  std::optional<double> rssSlopeMbPer100k() const;

 private:
  std::vector<FootprintSample> samples_;
};

}  // namespace imp::bench
