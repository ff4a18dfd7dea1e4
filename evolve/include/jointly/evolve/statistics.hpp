// Statistics for studies over seeds: quartiles of a sample, and the two-sided Mann–Whitney U test
// between two samples (are the values of one group stochastically larger than the other's?).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace jointly {

struct Quartiles {
  double q1 = 0, median = 0, q3 = 0;
};

// By linear interpolation between the sorted values, the p-quantile at position p (n - 1)
// (Hyndman and Fan's type 7, numpy's and R's default). An empty sample is a std::invalid_argument.
Quartiles quartiles(std::vector<double> sample);

// Up to this many values in each sample, without ties, the p-value comes from the exact
// distribution of U; otherwise from the normal approximation.
constexpr std::size_t kMaxExactSample = 50;

struct MannWhitney {
  double u = 0;        // of the first sample: the pairs (a, b) with a > b, a tie counting one half
  double p = 1;        // two-sided
  bool exact = false;  // false: the normal approximation with the tie and continuity corrections
};

// Two-sided p-value of U under the hypothesis that both samples come from one distribution.
// Exact: twice the smaller tail of U's distribution over all C(m + n, m) equally likely rank
// orders, at most 1. Approximate: z = (|U - mn/2| - 1/2) / sigma, sigma^2 = mn/12 ((N + 1) -
// sum over tie groups of (t^3 - t) / (N (N - 1))), p = erfc(z / sqrt 2); p = 1 when every value
// ties. An empty sample, or a value that is not finite, is a std::invalid_argument.
MannWhitney mann_whitney(std::span<const double> a, std::span<const double> b);

}  // namespace jointly
