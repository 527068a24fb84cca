// The statistics of the study report against published figures: dissertation Tables 5.4,
// 5.1 and 5.2 recomputed from their summaries; the studentized range against tabulated
// critical values and against closed forms it reduces to (k = 2, df = inf); the F test's
// p against the closed form of F(2, df).
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <vector>

#include "runtime/study/statistics.hpp"
#include "runtime/study/studentized_range.hpp"

namespace {

using imp::study::Anova;
using imp::study::GroupSummary;
using imp::study::oneWayAnova;

void expectRelative(double actual, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(actual, expected, std::fabs(expected) * tolerance) << what;
}

// Table 5.4: completion time, n = 10 per group, means and SDs as printed.
struct Table54Task {
  GroupSummary a, b, c;
  double ssBetween, ssWithin, ssTotal, msWithin, f;
};

const Table54Task kTable54[] = {
    {{10, 39.40, 9.652}, {10, 57.20, 4.894}, {10, 41.20, 11.331}, 1920.267, 2209.600, 4129.867, 81.837, 11.732},
    {{10, 51.60, 3.627}, {10, 72.60, 13.858}, {10, 58.40, 9.582}, 2296.267, 2673.200, 4969.467, 99.007, 11.596},
    {{10, 37.30, 3.335}, {10, 67.00, 19.050}, {10, 35.20, 7.941}, 6325.800, 3933.700, 10259.500, 145.693, 21.709},
    {{10, 52.10, 2.283}, {10, 92.40, 17.709}, {10, 74.60, 15.848}, 8157.267, 5129.700, 13286.967, 189.989, 21.468},
};

TEST(Statistics, Table54AnovaFromItsSummaries) {
  for (const Table54Task& t : kTable54) {
    const GroupSummary groups[] = {t.a, t.b, t.c};
    const Anova a = oneWayAnova(groups);
    // The SDs are printed to 3 decimals: the sums of squares agree to 0.1 %.
    expectRelative(a.ssBetween, t.ssBetween, 1e-3, "SS between");
    expectRelative(a.ssWithin, t.ssWithin, 1e-3, "SS within");
    expectRelative(a.ssTotal, t.ssTotal, 1e-3, "SS total");
    expectRelative(a.msWithin, t.msWithin, 1e-3, "MS within");
    expectRelative(a.f, t.f, 1e-3, "F");
    EXPECT_EQ(a.dfBetween, 2);
    EXPECT_EQ(a.dfWithin, 27);
    EXPECT_EQ(a.dfTotal, 29);
    EXPECT_LT(a.p, 0.0005) << "printed as 0,0";
    EXPECT_TRUE(a.note.empty()) << a.note;
  }
}

TEST(Statistics, Table54DescriptivesFromItsSummaries) {
  // Task 1, sample A: SE 3.052, 95 % interval 32.50 .. 46.30; Total: mean 45.93, SD 11.934.
  const auto a = imp::study::describe(kTable54[0].a);
  EXPECT_NEAR(a.se, 3.052, 5e-4);
  EXPECT_NEAR(a.ciLower, 32.50, 5e-3);
  EXPECT_NEAR(a.ciUpper, 46.30, 5e-3);
  EXPECT_TRUE(std::isnan(a.min)) << "a summary has no min";
  const GroupSummary task1[] = {kTable54[0].a, kTable54[0].b, kTable54[0].c};
  const GroupSummary total = imp::study::combine(task1);
  EXPECT_EQ(total.n, 30u);
  EXPECT_NEAR(total.mean, 45.93, 5e-3);
  EXPECT_NEAR(total.sd, 11.934, 1e-3);
  const auto t = imp::study::describe(total);
  EXPECT_NEAR(t.se, 2.179, 5e-4);
  EXPECT_NEAR(t.ciLower, 41.48, 5e-3);
  EXPECT_NEAR(t.ciUpper, 50.39, 5e-3);
}

// Counts (errors, Likert answers) are whole numbers: their sum and sum of squares are
// too, so the printed (rounded) mean and SD give the exact ones back.
GroupSummary fromCounts(std::size_t n, double mean, double sd) {
  const double dn = static_cast<double>(n);
  const double sum = std::round(mean * dn);
  const double squares = std::round((dn - 1) * sd * sd + dn * mean * mean);
  const double exactMean = sum / dn;
  return {n, exactMean, n > 1 ? std::sqrt((squares - dn * exactMean * exactMean) / (dn - 1)) : 0.0};
}

struct Table51Task {
  GroupSummary a, b, c;
  double ssBetween, ssWithin, f, p;
  int dfWithin;
};

TEST(Statistics, Table51ErrorAnovaWithUnequalGroups) {
  const Table51Task tasks[] = {
      {fromCounts(3, 1.33, 0.577), fromCounts(3, 1.00, 0), fromCounts(5, 1.00, 0), 0.242, 0.667, 1.455, 0.29, 8},
      {fromCounts(10, 1.40, 0.516), fromCounts(10, 1.30, 0.483), fromCounts(9, 1.11, 0.333), 0.404, 5.389, 0.975, 0.39,
       26},
      {fromCounts(9, 1.00, 0), fromCounts(4, 1.25, 0.5), fromCounts(7, 1.14, 0.378), 0.193, 1.607, 1.020, 0.38, 17},
      {fromCounts(10, 1.70, 0.483), fromCounts(10, 1.50, 0.707), fromCounts(8, 1.38, 0.518), 0.489, 8.475, 0.722, 0.50,
       25},
  };
  for (const Table51Task& t : tasks) {
    const GroupSummary groups[] = {t.a, t.b, t.c};
    const Anova a = oneWayAnova(groups);
    EXPECT_NEAR(a.ssBetween, t.ssBetween, 5e-4);
    EXPECT_NEAR(a.ssWithin, t.ssWithin, 5e-4);
    EXPECT_NEAR(a.f, t.f, 5e-4);
    EXPECT_NEAR(a.p, t.p, 5e-3);
    EXPECT_EQ(a.dfWithin, t.dfWithin);
  }
}

TEST(Statistics, Table52TwoGroupComparisons) {
  struct Item {
    GroupSummary a, b;
    double f, p;
  };
  const Item items[] = {{fromCounts(10, 4.00, 0.667), fromCounts(10, 4.50, 0.707), 2.65, 0.121},
                        {fromCounts(10, 3.80, 0.789), fromCounts(10, 3.40, 0.516), 1.80, 0.196},
                        {fromCounts(10, 1.40, 0.699), fromCounts(10, 1.40, 0.516), 0.00, 1.0},
                        {fromCounts(10, 4.50, 0.527), fromCounts(10, 4.00, 0.667), 3.46, 0.079}};
  for (const Item& item : items) {
    const GroupSummary groups[] = {item.a, item.b};
    const Anova a = oneWayAnova(groups);
    EXPECT_NEAR(a.f, item.f, 5e-3);
    EXPECT_NEAR(a.p, item.p, 5e-4);
  }
}

// F(2, df) has the survival function (1 + 2F/df)^(-df/2): the ANOVA's p of three groups.
TEST(Statistics, AnovaPValueMatchesTheClosedFormOfF2) {
  const Anova a = oneWayAnova({{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});  // MSw 1, SSb 54, F 27
  EXPECT_DOUBLE_EQ(a.ssWithin, 6);
  EXPECT_DOUBLE_EQ(a.ssBetween, 54);
  EXPECT_DOUBLE_EQ(a.f, 27);
  EXPECT_NEAR(a.p, std::pow(1 + 2 * 27.0 / 6, -3), 1e-12);  // 0.001
  for (const Table54Task& t : kTable54) {
    const GroupSummary groups[] = {t.a, t.b, t.c};
    const Anova b = oneWayAnova(groups);
    EXPECT_NEAR(b.p, std::pow(1 + 2 * b.f / 27, -13.5), 1e-12);
  }
}

TEST(Statistics, AnovaEdgeCasesSayWhy) {
  const Anova one = oneWayAnova({{1, 2, 3}});
  EXPECT_TRUE(std::isnan(one.f));
  EXPECT_NE(one.note.find("fewer than 2 groups"), std::string::npos);
  const Anova emptyGroup = oneWayAnova({{1, 2, 3}, {}, {4, 5, 6}});
  EXPECT_EQ(emptyGroup.groups, 2) << "a group without samples is left out";
  EXPECT_EQ(emptyGroup.dfBetween, 1);
  const Anova noWithin = oneWayAnova({{1, 1}, {2, 2}});
  EXPECT_TRUE(std::isinf(noWithin.f));
  EXPECT_EQ(noWithin.p, 0);
  EXPECT_NE(noWithin.note.find("F infinite"), std::string::npos);
  const Anova same = oneWayAnova({{3, 3}, {3, 3}});
  EXPECT_TRUE(std::isnan(same.f));
  EXPECT_NE(same.note.find("F undefined"), std::string::npos);
  const Anova singles = oneWayAnova({{1}, {2}, {4}});
  EXPECT_EQ(singles.dfWithin, 0);
  EXPECT_TRUE(std::isnan(singles.f));
  EXPECT_NE(singles.note.find("one sample per group"), std::string::npos);
  const auto d = imp::study::describe(std::vector<double>{7});
  EXPECT_EQ(d.mean, 7);
  EXPECT_TRUE(std::isnan(d.sd)) << "no SD of one sample";
  const auto tukey = imp::study::tukeyHsd(std::vector<GroupSummary>{{2, 1, 0}, {2, 2, 0}}, 0.05);
  EXPECT_TRUE(tukey.pairs.empty());
  EXPECT_FALSE(tukey.note.empty());
}

// Tabulated upper critical values of the studentized range (e.g. Harter 1960; R's
// qtukey gives the same to the digits shown).
TEST(StudentizedRange, CriticalValuesMatchTheTables) {
  struct Case {
    double alpha;
    int k;
    double df, q;
  };
  const Case cases[] = {{0.05, 3, 27, 3.506}, {0.05, 3, 10, 3.877}, {0.01, 4, 20, 5.018},      {0.05, 5, 20, 4.232},
                        {0.01, 3, 10, 5.270}, {0.05, 3, 6, 4.339},  {0.05, 3, INFINITY, 3.314}};
  for (const Case& c : cases) {
    EXPECT_NEAR(imp::study::studentizedRangeQuantile(1 - c.alpha, c.k, c.df), c.q, 1.5e-3)
        << "alpha " << c.alpha << " k " << c.k << " df " << c.df;
    EXPECT_NEAR(imp::study::studentizedRangeCdf(c.q, c.k, c.df), 1 - c.alpha, 2e-4);
  }
}

// The range of two normals is |X1 - X2| ~ sqrt(2) |Z|: P(Q <= q) = 2 T_df(q / sqrt(2)) - 1,
// and with df = inf 2 Phi(q / sqrt(2)) - 1.
TEST(StudentizedRange, TwoGroupsReduceToStudentT) {
  for (double df : {2.0, 5.0, 27.0, 200.0})
    for (double q : {0.5, 1.5, 2.9, 4.0, 7.5}) {
      const double expected = 2 * boost::math::cdf(boost::math::students_t(df), q / std::sqrt(2.0)) - 1;
      EXPECT_NEAR(imp::study::studentizedRangeCdf(q, 2, df), expected, 1e-9) << "q " << q << " df " << df;
    }
  const double normal = 2 * boost::math::cdf(boost::math::normal(), 3 / std::sqrt(2.0)) - 1;
  EXPECT_NEAR(imp::study::studentizedRangeCdf(3, 2, INFINITY), normal, 1e-10);
  EXPECT_TRUE(std::isnan(imp::study::studentizedRangeCdf(3, 1, 10)));
}

// Issue 30: groups whose means agree up to rounding (Table 5.2 item 3, 1.40 vs 1.40) give
// a q of 1e-15 or so; P(Q <= q) there is q times the density at 0, and it comes back at
// once - the narrow slices of the normal used to lose their digits to cancellation, and
// the quadratures then subdivided without end (`imp study report` never returned).
TEST(StudentizedRange, TinyRangesComeBackAtOnceAndLinearInQ) {
  const double slope = imp::study::studentizedRangeCdf(1e-3, 2, 18) / 1e-3;
  for (double q : {1e-6, 1e-8, 1e-12, 1e-15, 1e-300})
    expectRelative(imp::study::studentizedRangeCdf(q, 2, 18), slope * q, 1e-6, "k 2");
  EXPECT_LT(imp::study::studentizedRangeCdf(1e-10, 3, 27), 1e-15) << "k 3: the mass goes as q^2";
}

TEST(TukeyHsd, EqualMeansOfTable52Item3GiveP1) {
  // The answers behind 1.40 (0.699) and 1.40 (0.516): ten each, in a different order.
  const std::vector<double> a = {1, 1, 1, 1, 1, 1, 1, 2, 2, 3}, b = {2, 1, 2, 1, 2, 1, 2, 1, 1, 1};
  const std::vector<GroupSummary> groups = {imp::study::summaryOf(imp::study::describe(a)),
                                            imp::study::summaryOf(imp::study::describe(b))};
  const Anova anova = oneWayAnova(groups);
  EXPECT_NEAR(anova.f, 0, 1e-12);
  EXPECT_NEAR(anova.p, 1, 1e-9);
  auto tukey = imp::study::tukeyHsd(groups, 0.05);
  ASSERT_EQ(tukey.pairs.size(), 1u);
  EXPECT_NEAR(tukey.pairs[0].p, 1, 1e-9);
  // The same means one rounding apart, as a sum in another order may give them.
  std::vector<GroupSummary> apart = groups;
  apart[1].mean = std::nextafter(apart[1].mean, 2.0);
  tukey = imp::study::tukeyHsd(apart, 0.05);
  ASSERT_EQ(tukey.pairs.size(), 1u);
  EXPECT_GT(tukey.pairs[0].q, 0);
  EXPECT_NEAR(tukey.pairs[0].p, 1, 1e-9);
  EXPECT_NEAR(oneWayAnova(apart).p, 1, 1e-9);
}

// Tukey of two groups is the pooled two-sample t-test: the same p, q = sqrt(2) |t|.
TEST(TukeyHsd, TwoGroupsGiveTheTTestsP) {
  const std::vector<GroupSummary> groups = {{8, 10.0, 2.0}, {6, 12.5, 3.0}};
  const auto tukey = imp::study::tukeyHsd(groups, 0.05);
  ASSERT_EQ(tukey.pairs.size(), 1u);
  const double pooled = std::sqrt((7 * 4.0 + 5 * 9.0) / 12), se = pooled * std::sqrt(1.0 / 8 + 1.0 / 6);
  const double t = 2.5 / se, p = 2 * boost::math::cdf(complement(boost::math::students_t(12), t));
  EXPECT_NEAR(tukey.pairs[0].se, se, 1e-12);
  EXPECT_NEAR(tukey.pairs[0].q, std::sqrt(2.0) * t, 1e-12);
  EXPECT_NEAR(tukey.pairs[0].p, p, 1e-9);
  EXPECT_NEAR(tukey.pairs[0].p, oneWayAnova(groups).p, 1e-9) << "F = t^2";
  EXPECT_DOUBLE_EQ(tukey.pairs[0].meanDiff, -2.5);
  // The interval is diff +- t(0.975; 12) SE, as the t-test's.
  const double tCrit = boost::math::quantile(complement(boost::math::students_t(12), 0.025));
  EXPECT_NEAR(tukey.pairs[0].ciUpper, -2.5 + tCrit * se, 1e-6);
}

TEST(TukeyHsd, ThreeGroupsAgainstTheCriticalValue) {
  // Means 2, 5, 8, MSw 1, n 3, df 6: q(A,B) = 3 sqrt(3) = 5.196 lies between the tabulated
  // q(0.05; 3, 6) = 4.339 and q(0.01; 3, 6) = 6.331; q(A,C) = 10.39 beyond both.
  const auto tukey = imp::study::tukeyHsd(std::vector<GroupSummary>{{3, 2, 1}, {3, 5, 1}, {3, 8, 1}}, 0.05);
  ASSERT_EQ(tukey.pairs.size(), 3u);
  EXPECT_NEAR(tukey.qCritical, 4.339, 1.5e-3);
  const auto& ab = tukey.pairs[0];
  EXPECT_EQ(ab.a, 0u);
  EXPECT_EQ(ab.b, 1u);
  EXPECT_NEAR(ab.q, 3 * std::sqrt(3.0), 1e-12);
  EXPECT_GT(ab.p, 0.01);
  EXPECT_LT(ab.p, 0.05);
  EXPECT_TRUE(ab.significant);
  EXPECT_LT(tukey.pairs[1].p, 0.01);
  // At q = q critical the p is alpha; the interval excludes 0 exactly when p < alpha.
  EXPECT_NEAR(1 - imp::study::studentizedRangeCdf(tukey.qCritical, 3, 6), 0.05, 1e-6);
  for (const auto& p : tukey.pairs) EXPECT_EQ(p.significant, p.ciUpper < 0 || p.ciLower > 0);
}

}  // namespace
