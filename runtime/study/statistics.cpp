#include "runtime/study/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "runtime/study/studentized_range.hpp"

namespace imp::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The interval of the mean from n, mean and SD: Student t with n-1 df.
void setInterval(Descriptives& d, double confidence) {
  if (d.n < 2) return;
  d.se = d.sd / std::sqrt(static_cast<double>(d.n));
  const boost::math::students_t t(static_cast<double>(d.n - 1));
  const double half = boost::math::quantile(complement(t, (1 - confidence) / 2)) * d.se;
  d.ciLower = d.mean - half;
  d.ciUpper = d.mean + half;
}

Descriptives empty() { return {0, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN}; }

std::vector<GroupSummary> withSamples(std::span<const GroupSummary> groups) {
  std::vector<GroupSummary> kept;
  for (const GroupSummary& g : groups)
    if (g.n > 0) kept.push_back(g);
  return kept;
}

}  // namespace

bool Anova::defined() const { return !std::isnan(f) && !std::isnan(p); }

Descriptives describe(std::span<const double> samples, double confidence) {
  Descriptives d = empty();
  d.n = samples.size();
  if (samples.empty()) return d;
  const auto [lo, hi] = std::minmax_element(samples.begin(), samples.end());
  d.min = *lo;
  d.max = *hi;
  // Equal samples give an SD of exactly 0 (not the rounding of their mean's sum), so
  // that "no variance" is recognised as such further on.
  if (d.min == d.max) {
    d.mean = d.min;
    d.sd = d.n > 1 ? 0.0 : kNaN;
  } else {
    double sum = 0;
    for (double x : samples) sum += x;
    d.mean = sum / static_cast<double>(d.n);
    double squares = 0;  // two passes: no cancellation of large sums
    for (double x : samples) squares += (x - d.mean) * (x - d.mean);
    d.sd = std::sqrt(squares / static_cast<double>(d.n - 1));
  }
  setInterval(d, confidence);
  return d;
}

Descriptives describe(const GroupSummary& group, double confidence) {
  Descriptives d = empty();
  d.n = group.n;
  if (group.n == 0) return d;
  d.mean = group.mean;
  d.sd = group.n > 1 ? group.sd : kNaN;
  setInterval(d, confidence);
  return d;
}

GroupSummary summaryOf(const Descriptives& d) { return {d.n, d.n > 0 ? d.mean : 0.0, d.n > 1 ? d.sd : 0.0}; }

GroupSummary combine(std::span<const GroupSummary> groups) {
  GroupSummary total;
  double sum = 0;
  for (const GroupSummary& g : groups) total.n += g.n, sum += static_cast<double>(g.n) * g.mean;
  if (total.n == 0) return total;
  total.mean = sum / static_cast<double>(total.n);
  double squares = 0;
  for (const GroupSummary& g : groups) {
    if (g.n > 1) squares += static_cast<double>(g.n - 1) * g.sd * g.sd;
    squares += static_cast<double>(g.n) * (g.mean - total.mean) * (g.mean - total.mean);
  }
  total.sd = total.n > 1 ? std::sqrt(squares / static_cast<double>(total.n - 1)) : 0.0;
  return total;
}

Anova oneWayAnova(std::span<const GroupSummary> all) {
  Anova a;
  a.msBetween = a.msWithin = a.f = a.p = kNaN;
  const std::vector<GroupSummary> groups = withSamples(all);
  const GroupSummary total = combine(groups);
  a.groups = static_cast<int>(groups.size());
  for (const GroupSummary& g : groups) {
    a.ssBetween += static_cast<double>(g.n) * (g.mean - total.mean) * (g.mean - total.mean);
    if (g.n > 1) a.ssWithin += static_cast<double>(g.n - 1) * g.sd * g.sd;
  }
  a.ssTotal = a.ssBetween + a.ssWithin;
  a.dfBetween = a.groups - 1;
  a.dfTotal = static_cast<int>(total.n) - 1;
  a.dfWithin = static_cast<int>(total.n) - a.groups;
  if (a.groups < 2) {
    a.dfBetween = std::max(a.dfBetween, 0);
    a.note = "fewer than 2 groups with data: no comparison";
    return a;
  }
  a.msBetween = a.ssBetween / a.dfBetween;
  if (a.dfWithin < 1) {
    a.note = "one sample per group: no variance within the groups to compare with, F undefined";
    return a;
  }
  a.msWithin = a.ssWithin / a.dfWithin;
  if (a.ssWithin == 0) {
    if (a.ssBetween == 0) {
      a.note = "every value the same: F undefined";
      return a;
    }
    a.f = std::numeric_limits<double>::infinity();
    a.p = 0;
    a.note = "no variance within the groups: F infinite";
    return a;
  }
  a.f = a.msBetween / a.msWithin;
  a.p = boost::math::cdf(complement(boost::math::fisher_f(a.dfBetween, a.dfWithin), a.f));
  return a;
}

Anova oneWayAnova(const std::vector<std::vector<double>>& samples) {
  std::vector<GroupSummary> groups;
  for (const std::vector<double>& s : samples) groups.push_back(summaryOf(describe(s)));
  return oneWayAnova(groups);
}

TukeyHsd tukeyHsd(std::span<const GroupSummary> groups, double alpha) {
  TukeyHsd t;
  t.qCritical = kNaN;
  const Anova anova = oneWayAnova(groups);
  if (anova.groups < 2 || anova.dfWithin < 1 || !(anova.msWithin > 0)) {
    t.note = anova.groups < 2 ? "fewer than 2 groups with data"
                              : "no variance within the groups: no standard error for the differences";
    return t;
  }
  const int k = anova.groups;
  const double df = anova.dfWithin;
  t.qCritical = studentizedRangeQuantile(1 - alpha, k, df);
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      if (groups[a].n == 0 || groups[b].n == 0) continue;
      TukeyPair pair{a, b, groups[a].mean - groups[b].mean, kNaN, kNaN, kNaN, kNaN, kNaN, false};
      const double inverseN = 1.0 / static_cast<double>(groups[a].n) + 1.0 / static_cast<double>(groups[b].n);
      pair.se = std::sqrt(anova.msWithin * inverseN);
      pair.q = std::fabs(pair.meanDiff) / (pair.se / std::sqrt(2.0));
      pair.p = std::max(0.0, 1 - studentizedRangeCdf(pair.q, k, df));
      const double half = t.qCritical / std::sqrt(2.0) * pair.se;
      pair.ciLower = pair.meanDiff - half;
      pair.ciUpper = pair.meanDiff + half;
      pair.significant = pair.p < alpha;
      t.pairs.push_back(pair);
    }
  return t;
}

}  // namespace imp::study
