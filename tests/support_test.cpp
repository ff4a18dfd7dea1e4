// The support polygon and gamma of eq. 4 on hand-computed cases.
#include <jointly/core/support.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

// Two 0.2 x 0.1 soles side by side: hull = the rectangle [0, 0.2] x [0, 0.3], centre (0.1, 0.15).
SupportPolygon two_soles() {
  return convex_support({{0, 0}, {0.2, 0}, {0, 0.1}, {0.2, 0.1}, {0, 0.2}, {0.2, 0.2}, {0, 0.3}, {0.2, 0.3}});
}

TEST(Support, HullOfTwoSolesIsTheirBoundingRectangle) {
  const SupportPolygon p = two_soles();
  ASSERT_EQ(p.vertices.size(), 4u);
  EXPECT_NEAR(p.centre.x(), 0.1, 1e-15);
  EXPECT_NEAR(p.centre.y(), 0.15, 1e-15);
}

TEST(Support, GammaIsOneAtTheCentreZeroOnTheEdgeAndLinearBetween) {
  const SupportPolygon p = two_soles();
  EXPECT_DOUBLE_EQ(support_geometry(p, {0.1, 0.15}).gamma, 1.0);
  EXPECT_NEAR(support_geometry(p, {0.0, 0.15}).gamma, 0.0, 1e-15);
  // Half way from the centre to the x = 0.2 edge: D1 = 0.05, D2 = 0.05.
  const SupportGeometry g = support_geometry(p, {0.15, 0.15});
  EXPECT_NEAR(g.edge_distance, 0.05, 1e-15);
  EXPECT_NEAR(g.centre_distance, 0.05, 1e-15);
  EXPECT_NEAR(g.gamma, 0.5, 1e-15);
  // Off-axis: closest edge x = 0.2 at D1 = 0.02; D2 = |(0.08, 0.1)|.
  const SupportGeometry h = support_geometry(p, {0.18, 0.25});
  EXPECT_NEAR(h.edge_distance, 0.02, 1e-15);
  EXPECT_NEAR(h.gamma, 0.02 / (0.02 + std::hypot(0.08, 0.1)), 1e-15);
}

TEST(Support, OutsideThePolygonGammaIsZeroAndTheMarginNegative) {
  const SupportGeometry g = support_geometry(two_soles(), {0.25, 0.4});
  EXPECT_EQ(g.gamma, 0.0);
  EXPECT_NEAR(g.edge_distance, -std::hypot(0.05, 0.1), 1e-15);
}

}  // namespace
}  // namespace jointly
