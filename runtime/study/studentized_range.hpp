#pragma once
// The studentized range distribution (the range of k standard normal samples divided by
// an independent estimate of their SD on df degrees of freedom): what Tukey's HSD reads
// its p-values and critical values from. Boost.Math has no such distribution, so it is
// integrated here over Boost's normal and chi-squared densities (studentized_range.cpp
// cites the formula).
namespace imp::study {

// P(Q <= q; k, df). k >= 2, df > 0 (df = +inf: the range of k normals with known SD).
// NaN for parameters outside those.
double studentizedRangeCdf(double q, int k, double df);
// The q with P(Q <= q; k, df) = probability, for probability in (0, 1).
double studentizedRangeQuantile(double probability, int k, double df);

}  // namespace imp::study
