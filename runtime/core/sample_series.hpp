#pragma once
// A series of measurements (milliseconds, millimetres, ...) in fixed memory, however
// long the run: every sample goes into a log-spaced histogram (0.5 % relative width,
// so a percentile is within 0.5 % of the exact one) with the exact minimum and maximum,
// and the first kKeep samples are also kept in order for plots and per-frame checks, in
// a buffer filled in at the first sample: a daemon left running for days holds the same
// ~100 KB per series as a 10k-frame run, resident from its first frame (a vector per
// stage grew by ~40 MB an hour at 90 Hz; one that grows to its cap showed as growth in
// the soak for the first 100k frames).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace imp {

// The one quantile rule of every statistics and benchmark figure: the nearest rank,
// the sorted samples' element at index round(q * (n - 1)), halves rounded up (so the
// 0.5-quantile of an even count is the upper median). That index is Hyndman & Fan's
// type 7 (R's default, numpy's "linear") rounded instead of interpolated: numpy's
// method="nearest" but for exact halves, which numpy rounds to the even index. Chosen
// over interpolation because SampleSeries' histogram can only answer with a sample's
// bin, and most figures (stats.json, bench pipeline, haptics, vision) already used it.
inline std::size_t quantileRank(std::size_t n, double q) {
  if (n == 0 || !(q > 0)) return 0;
  return std::min(n - 1, static_cast<std::size_t>(std::min(q, 1.0) * static_cast<double>(n - 1) + 0.5));
}

// The q-quantile (0..1) of samples already sorted; 0 for none.
inline double quantileOfSorted(std::span<const double> sorted, double q) {
  return sorted.empty() ? 0.0 : sorted[quantileRank(sorted.size(), q)];
}

// The q-quantile (0..1) of unsorted samples; 0 for none. Partial ordering is enough for
// one quantile; sort once and use quantileOfSorted for several.
inline double quantile(std::vector<double> samples, double q) {
  if (samples.empty()) return 0;
  const auto at = samples.begin() + static_cast<std::ptrdiff_t>(quantileRank(samples.size(), q));
  std::nth_element(samples.begin(), at, samples.end());
  return *at;
}

class SampleSeries {
 public:
  static constexpr std::size_t kKeep = 10'000;  // the longest benchmark plot (bench pipeline)

  // A run that knows its length keeps only that many (a smaller buffer).
  void reserve(std::size_t n) { keepLimit_ = std::clamp<std::size_t>(n, 1, kKeep); }
  void push_back(double v) {
    if (count_++ == 0) {
      min_ = max_ = v;
      kept_.assign(keepLimit_, 0.0);  // written now: the memory is resident from the start
    }
    min_ = std::min(min_, v);
    max_ = std::max(max_, v);
    last_ = v;
    ++bins_[binOf(v)];
    if (keptCount_ < kept_.size()) kept_[keptCount_++] = v;
  }

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  double back() const { return last_; }
  double max() const { return max_; }
  double min() const { return min_; }
  // The first kKeep samples, in order.
  std::span<const double> series() const { return {kept_.data(), keptCount_}; }
  double operator[](std::size_t i) const { return kept_[i]; }

  // The q-quantile (0..1) by quantileRank's rule, to the bin's resolution; exact at 0 and 1.
  double quantile(double q) const {
    if (count_ == 0) return 0;
    if (q <= 0) return min_;
    if (q >= 1) return max_;
    const std::uint64_t rank = quantileRank(count_, q);
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (seen > rank) return std::clamp(valueOf(b), min_, max_);
    }
    return max_;
  }

 private:
  // Bin 0 holds everything at or below kSmallest (zero included); then bins of a
  // constant ratio up to kLargest; the last bin holds what lies beyond.
  static constexpr double kSmallest = 1e-6, kLargest = 1e7, kRatio = 1.01;
  static constexpr std::size_t kBins = 3050;  // ln(1e13) / ln(1.01) = 3008, and room
  static std::size_t binOf(double v) {
    if (!(v > kSmallest)) return 0;
    if (v >= kLargest) return kBins - 1;
    const double b = std::log(v / kSmallest) / std::log(kRatio);
    return std::min<std::size_t>(kBins - 2, 1 + static_cast<std::size_t>(b));
  }
  // The geometric middle of bin b (0 for the bottom bin).
  static double valueOf(std::size_t b) {
    if (b == 0) return 0;
    return kSmallest * std::pow(kRatio, static_cast<double>(b) - 0.5);
  }

  std::array<std::uint32_t, kBins> bins_{};
  std::vector<double> kept_;
  std::size_t keptCount_ = 0, keepLimit_ = kKeep;
  std::uint64_t count_ = 0;
  double min_ = 0, max_ = 0, last_ = 0;
};

}  // namespace imp
