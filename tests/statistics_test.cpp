// Quartiles and the Mann–Whitney U test against hand-computed cases and a published table.
#include <jointly/evolve/statistics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace jointly {
namespace {

TEST(Quartiles, InterpolateBetweenSortedValues) {
  // Positions (n - 1) p in the sorted sample: for 1 2 3 4, 0.75, 1.5 and 2.25.
  const Quartiles q = quartiles({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  const Quartiles odd = quartiles({3, 1, 2});
  EXPECT_DOUBLE_EQ(odd.q1, 1.5);
  EXPECT_DOUBLE_EQ(odd.median, 2);
  EXPECT_DOUBLE_EQ(odd.q3, 2.5);
  const Quartiles one = quartiles({7});
  EXPECT_EQ(one.q1, 7);
  EXPECT_EQ(one.q3, 7);
  EXPECT_THROW(quartiles({}), std::invalid_argument);
}

TEST(MannWhitney, ExactPValuesOfSmallSamplesByHand) {
  // 2 values against 3: C(5, 2) = 10 equally likely rank orders, whose U are 0 1 2 2 3 3 4 4 5 6
  // (one order each for U = 0 and U = 1).
  const std::vector<double> low = {1, 2}, high = {3, 4, 5};
  const MannWhitney separated = mann_whitney(low, high);
  EXPECT_TRUE(separated.exact);
  EXPECT_EQ(separated.u, 0);
  EXPECT_DOUBLE_EQ(separated.p, 2 * 1.0 / 10);
  // 3 beats 2 once: U = 1, P(U <= 1) = 2/10.
  const std::vector<double> a = {1, 3}, b = {2, 4, 5};
  const MannWhitney one = mann_whitney(a, b);
  EXPECT_EQ(one.u, 1);
  EXPECT_DOUBLE_EQ(one.p, 2 * 2.0 / 10);
  // The other way round: U = 6 - 1, the same p.
  const MannWhitney swapped = mann_whitney(b, a);
  EXPECT_EQ(swapped.u, 5);
  EXPECT_DOUBLE_EQ(swapped.p, one.p);
  // U = 2: P(U <= 2) = 4/10 is the smaller tail. U = 3 is the middle: both tails 6/10, p = 1.
  const std::vector<double> c = {1, 4}, d = {2, 3, 5}, e = {1, 5}, f = {2, 3, 4};
  EXPECT_DOUBLE_EQ(mann_whitney(c, d).p, 2 * 4.0 / 10);
  EXPECT_EQ(mann_whitney(e, f).u, 3);
  EXPECT_EQ(mann_whitney(e, f).p, 1.0);
}

TEST(MannWhitney, TheTabulatedCriticalValueForTenAgainstTen) {
  // Tables of the U test give 23 as the critical value of n1 = n2 = 10 at the two-sided 0.05
  // level: U <= 23 is significant, U = 24 is not. Ranks 1 to 20, the first sample's summing to
  // U + 55.
  auto p_for = [](std::vector<double> first) {
    std::vector<double> second;
    for (int r = 1; r <= 20; ++r)
      if (std::find(first.begin(), first.end(), r) == first.end()) second.push_back(r);
    const MannWhitney t = mann_whitney(first, second);
    EXPECT_TRUE(t.exact);
    return t;
  };
  const MannWhitney at = p_for({1, 2, 3, 4, 5, 6, 7, 12, 18, 20}), above = p_for({1, 2, 3, 4, 5, 6, 7, 13, 18, 20});
  EXPECT_EQ(at.u, 23);
  EXPECT_EQ(above.u, 24);
  EXPECT_LE(at.p, 0.05);
  EXPECT_GT(above.p, 0.05);
}

TEST(MannWhitney, NormalApproximationWithTiesByHand) {
  // Pooled and sorted: 1a 2a 2a 2b 3a 3b 4b 4b 5a 6b 7b (N = 11). Midranks: 1; the three 2s 3;
  // the two 3s 5.5; the two 4s 7.5; then 9, 10, 11. The first sample's rank sum is
  // 1 + 3 + 3 + 5.5 + 9 = 21.5, so U = 21.5 - 15 = 6.5 (= 0 + 0.5 + 0.5 + 1.5 + 4 pair by pair).
  // mn = 30, mean 15; ties: (27 - 3) + (8 - 2) + (8 - 2) = 36, so
  // sigma^2 = 30/12 (12 - 36/110) = 29.1818..., z = (8.5 - 0.5) / sigma = 1.480928, and
  // p = erfc(z / sqrt 2) = 0.138626.
  const std::vector<double> a = {1, 2, 2, 3, 5}, b = {2, 3, 4, 4, 6, 7};
  const MannWhitney t = mann_whitney(a, b);
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.u, 6.5);
  EXPECT_NEAR(t.p, 0.1386259, 1e-6);
  EXPECT_DOUBLE_EQ(mann_whitney(b, a).p, t.p);
}

TEST(MannWhitney, AllTiedOrBadSamples) {
  const std::vector<double> same = {2, 2, 2}, empty, nan = {1, std::nan("")};
  EXPECT_EQ(mann_whitney(same, same).p, 1.0);
  EXPECT_EQ(mann_whitney(same, same).u, 4.5);
  EXPECT_THROW(mann_whitney(same, empty), std::invalid_argument);
  EXPECT_THROW(mann_whitney(same, nan), std::invalid_argument);
}

TEST(MannWhitney, CompleteSeparationHasTheSmallestExactP) {
  // 5 against 7 with every value of the first below the other's: only one of the C(12, 5) = 792
  // rank orders gives U = 0 (and one U = 35), so p = 2/792 either way round.
  const std::vector<double> first = {1, 2, 3, 4, 5}, rest = {6, 7, 8, 9, 10, 11, 12};
  EXPECT_DOUBLE_EQ(mann_whitney(first, rest).p, 2.0 / 792);
  EXPECT_DOUBLE_EQ(mann_whitney(rest, first).p, 2.0 / 792);
}

}  // namespace
}  // namespace jointly
