// SampleSeries: percentiles from the histogram within its 0.5 % resolution of the exact
// ones, exact extremes, and memory that stops growing however many samples arrive; and the
// one quantile rule (quantileRank) against values computed with numpy.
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

// The references are numpy 1.24.2's np.quantile(a, q, method="nearest") (Debian 12's
// python3-numpy), run apart from this code; only index ties differ from it, below.
TEST(Quantile, MatchesNumpysNearestMethodAwayFromTies) {
  const std::vector<double> ten = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};  // unsorted on purpose
  const std::pair<double, double> tenRefs[] = {{0, 1}, {0.25, 3}, {0.9, 9}, {0.95, 10}, {0.99, 10}, {1, 10}};
  for (auto [q, ref] : tenRefs) EXPECT_EQ(quantile(ten, q), ref) << "q = " << q;
  const std::vector<double> five = {15, 20, 35, 40, 50};
  const std::pair<double, double> fiveRefs[] = {{0.05, 15}, {0.3, 20}, {0.4, 35}, {0.5, 35}, {1, 50}};
  for (auto [q, ref] : fiveRefs) {
    EXPECT_EQ(quantile(five, q), ref) << "q = " << q;
    EXPECT_EQ(quantileOfSorted(five, q), ref) << "q = " << q;
  }
  EXPECT_EQ(quantile({3, 1, 2}, 0.5), 2);
  EXPECT_EQ(quantile({3, 1, 2}, 0.8), 3);
  EXPECT_EQ(quantile({7}, 0.5), 7);
}

// Where q * (n - 1) ends in exactly .5, numpy rounds to the even index (np.quantile of
// 1..10 at 0.5 is 5, of 1..6 is 3); the rule here rounds up, the upper median, as the
// figures before it did.
TEST(Quantile, RoundsHalvesUpAndHandlesTheEdges) {
  EXPECT_EQ(quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.5), 6);
  EXPECT_EQ(quantile({1, 2, 3, 4, 5, 6}, 0.5), 4);
  EXPECT_EQ(quantile({1, 2, 3, 4}, 0.5), 3);  // numpy agrees: index 1.5 rounds to 2 either way
  EXPECT_EQ(quantile({}, 0.5), 0);
  EXPECT_EQ(quantile({4, 2}, -1), 2);
  EXPECT_EQ(quantile({4, 2}, 2), 4);
  EXPECT_EQ(quantileRank(0, 0.5), 0u);
  EXPECT_EQ(quantileRank(100, 0.99), 98u);  // 0.99 * 99 = 98.01
}

TEST(Quantile, TheSeriesAnswersWithTheSameRankToItsResolution) {
  SampleSeries s;
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) {
    s.push_back(i * 0.5);
    v.push_back(i * 0.5);
  }
  for (double q : {0.1, 0.5, 0.95, 0.99}) EXPECT_NEAR(s.quantile(q), quantile(v, q), quantile(v, q) * 0.006) << q;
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
