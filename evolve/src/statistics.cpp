#include <jointly/evolve/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace jointly {
namespace {

void require_finite(std::span<const double> sample) {
  if (sample.empty()) throw std::invalid_argument("statistics: an empty sample");
  if (!std::all_of(sample.begin(), sample.end(), [](double v) { return std::isfinite(v); }))
    throw std::invalid_argument("statistics: a value that is not finite");
}

// The number of rank orders of m values of one sample and n of the other that give U = u, for
// every u from 0 to mn. The largest value either belongs to the first sample, which then beats
// all n of the other's, or to the second: f(u; m, n) = f(u - n; m - 1, n) + f(u; m, n - 1).
// Sums of whole numbers only: exact in doubles as long as they stay below 2^53, and within a
// relative 1e-16 beyond.
std::vector<double> u_counts(std::size_t m, std::size_t n) {
  std::vector<std::vector<double>> row(n + 1, std::vector<double>{1.0});  // f(.; 0, j) for every j
  for (std::size_t i = 1; i <= m; ++i) {
    std::vector<std::vector<double>> next(n + 1);
    next[0] = {1.0};
    for (std::size_t j = 1; j <= n; ++j) {
      next[j].assign(i * j + 1, 0.0);
      for (std::size_t u = 0; u < next[j - 1].size(); ++u) next[j][u] += next[j - 1][u];
      for (std::size_t u = 0; u < row[j].size(); ++u) next[j][u + j] += row[j][u];
    }
    row = std::move(next);
  }
  return row[n];
}

double exact_p(double u, std::size_t m, std::size_t n) {
  const std::vector<double> counts = u_counts(m, n);
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  const auto k = static_cast<std::size_t>(u);
  const double lower = std::accumulate(counts.begin(), counts.begin() + static_cast<long>(k) + 1, 0.0);
  const double upper = std::accumulate(counts.begin() + static_cast<long>(k), counts.end(), 0.0);
  return std::min(1.0, 2 * std::min(lower, upper) / total);
}

}  // namespace

Quartiles quartiles(std::vector<double> sample) {
  require_finite(sample);
  std::sort(sample.begin(), sample.end());
  auto at = [&](double p) {
    const double position = p * static_cast<double>(sample.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, sample.size() - 1);
    return sample[below] + (position - static_cast<double>(below)) * (sample[above] - sample[below]);
  };
  return {at(0.25), at(0.5), at(0.75)};
}

MannWhitney mann_whitney(std::span<const double> a, std::span<const double> b) {
  require_finite(a);
  require_finite(b);
  const std::size_t m = a.size(), n = b.size(), total = m + n;
  // Midranks of the pooled values, and the tie groups' sizes for the variance.
  std::vector<std::pair<double, bool>> pooled;  // value, from the first sample
  for (double v : a) pooled.emplace_back(v, true);
  for (double v : b) pooled.emplace_back(v, false);
  std::sort(pooled.begin(), pooled.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  double rank_sum = 0, tie_term = 0;
  for (std::size_t start = 0; start < total;) {
    std::size_t end = start;
    while (end < total && pooled[end].first == pooled[start].first) ++end;
    const double t = static_cast<double>(end - start), midrank = (static_cast<double>(start + end) + 1) / 2;
    for (std::size_t k = start; k < end; ++k)
      if (pooled[k].second) rank_sum += midrank;
    tie_term += t * t * t - t;
    start = end;
  }
  const double md = static_cast<double>(m), nd = static_cast<double>(n), N = static_cast<double>(total);
  MannWhitney result;
  result.u = rank_sum - md * (md + 1) / 2;
  if (tie_term == 0 && m <= kMaxExactSample && n <= kMaxExactSample) {
    result.exact = true;
    result.p = exact_p(result.u, m, n);
    return result;
  }
  const double variance = md * nd / 12 * ((N + 1) - tie_term / (N * (N - 1)));
  if (variance <= 0) return result;  // every value ties: no evidence either way
  const double z = std::max(0.0, std::abs(result.u - md * nd / 2) - 0.5) / std::sqrt(variance);
  result.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return result;
}

}  // namespace jointly
