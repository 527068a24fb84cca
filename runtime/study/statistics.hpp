#pragma once
// The statistics of the study report (dissertation 5.3.4, Tables 5.1-5.4): descriptives
// per group, the one-way ANOVA and Tukey's HSD after it. Figures that cannot be computed
// (an SD of one sample, an F without variance within the groups) are NaN or infinite and
// come with a note that says why, so a table shows "-" and a reason instead of a number
// that means nothing. The distributions are Boost.Math's (studentized_range.hpp for the
// one Boost does not have).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace imp::study {

// Table 5.4's upper layout: N, mean, SD (n-1), standard error, the 95 % confidence
// interval of the mean (Student t, n-1 df), min and max.
struct Descriptives {
  std::size_t n = 0;
  double mean, sd, se, ciLower, ciUpper, min, max;  // NaN where n is too small
};

// What the ANOVA needs of a group, from raw samples or from a published table.
struct GroupSummary {
  std::size_t n = 0;
  double mean = 0, sd = 0;  // sd with n-1; ignored (0) when n < 2
};

Descriptives describe(std::span<const double> samples, double confidence = 0.95);
// The descriptives of a group known only by its summary: no min and max (NaN).
Descriptives describe(const GroupSummary& group, double confidence = 0.95);
// The groups taken together (the "Total" row): the grand mean and the SD about it.
GroupSummary combine(std::span<const GroupSummary> groups);
GroupSummary summaryOf(const Descriptives& d);

// Table 5.4's lower layout. Groups without samples are left out (k counts the others).
struct Anova {
  double ssBetween = 0, ssWithin = 0, ssTotal = 0;
  int dfBetween = 0, dfWithin = 0, dfTotal = 0;
  double msBetween, msWithin, f, p;  // NaN when undefined; f = +inf, p = 0 when the groups
                                     // differ but do not vary within
  int groups = 0;                    // k: groups with at least one sample
  std::string note;                  // empty when F and p are defined and finite
  bool defined() const;              // F and p are numbers (possibly F = inf)
};

Anova oneWayAnova(std::span<const GroupSummary> groups);
Anova oneWayAnova(const std::vector<std::vector<double>>& samples);

// One pair of Tukey's HSD (Tukey-Kramer for unequal n) after an ANOVA. `se` is SPSS's
// standard error of the difference, sqrt(MSw (1/na + 1/nb)); q = |diff| / sqrt(MSw/2
// (1/na + 1/nb)) is the studentized range statistic; p = P(Q > q; k, dfWithin); the
// interval is the simultaneous (1 - alpha) one.
struct TukeyPair {
  std::size_t a = 0, b = 0;  // indices into the groups given
  double meanDiff, se, q, p, ciLower, ciUpper;
  bool significant = false;  // p < alpha
};

struct TukeyHsd {
  std::vector<TukeyPair> pairs;  // (0,1), (0,2) ... (1,2) ...: groups with n >= 1 only
  double qCritical;              // q(1 - alpha; k, dfWithin)
  std::string note;              // why there are no pairs, when there are none
};

TukeyHsd tukeyHsd(std::span<const GroupSummary> groups, double alpha);

}  // namespace imp::study
