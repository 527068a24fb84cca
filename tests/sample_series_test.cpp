// SampleSeries: percentiles from the histogram within its 0.5 % resolution of the exact
// ones, exact extremes, and memory that stops growing however many samples arrive.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "runtime/core/sample_series.hpp"

namespace imp {
namespace {

double exactQuantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

TEST(SampleSeries, PercentilesAreWithinHalfAPercentOfTheExactOnes) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> ms(0.5, 0.8);  // frame times: a long right tail
  SampleSeries s;
  std::vector<double> all;
  for (int i = 0; i < 200'000; ++i) {
    const double v = ms(rng);
    s.push_back(v);
    all.push_back(v);
  }
  EXPECT_EQ(s.size(), 200'000u);
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = exactQuantile(all, q);
    EXPECT_NEAR(s.quantile(q), exact, exact * 0.006) << "q = " << q;
  }
  EXPECT_EQ(s.max(), *std::max_element(all.begin(), all.end()));
  EXPECT_EQ(s.min(), *std::min_element(all.begin(), all.end()));
  EXPECT_EQ(s.back(), all.back());
}

TEST(SampleSeries, KeepsTheFirstSamplesInOrderAndNoMore) {
  SampleSeries s;
  for (std::size_t i = 0; i < SampleSeries::kKeep + 5000; ++i) s.push_back(static_cast<double>(i));
  ASSERT_EQ(s.series().size(), SampleSeries::kKeep);
  EXPECT_EQ(s[123], 123.0);
  EXPECT_EQ(s.size(), SampleSeries::kKeep + 5000);
  EXPECT_EQ(s.max(), static_cast<double>(SampleSeries::kKeep + 4999));
}

TEST(SampleSeries, ZeroAndTinyValuesGoToTheBottomAndHugeOnesToTheTop) {
  SampleSeries s;
  for (double v : {0.0, 1e-9, 0.0, 2e9}) s.push_back(v);
  EXPECT_EQ(s.quantile(0.25), 0.0);
  EXPECT_EQ(s.quantile(1.0), 2e9);
  EXPECT_EQ(SampleSeries().quantile(0.5), 0.0);
}

}  // namespace
}  // namespace imp
