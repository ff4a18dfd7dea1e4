// The support polygon (convex hull of the soles on the floor) and the balance blend of eq. 4.
#pragma once

#include <jointly/core/frame.hpp>

#include <vector>

namespace jointly {

struct SupportPolygon {
  std::vector<Vec2> vertices;  // counter-clockwise, convex
  Vec2 centre = Vec2::Zero();  // area centroid: the "centre of the footprint"

  bool empty() const { return vertices.size() < 3; }
};

// Convex hull of floor points (Andrew's monotone chain), with its centroid. Points that bound no
// area (fewer than three, or all on a line) give an empty polygon: no balance objective.
SupportPolygon convex_support(std::vector<Vec2> points);

struct SupportGeometry {
  double edge_distance = 0;    // D1: to the closest edge; negative outside the polygon
  double centre_distance = 0;  // D2: to the centre
  double gamma = 1;            // share of the target objective (eq. 4)
};

// gamma = D1 / (D1 + D2): 1 at the centre, 0 on the edge and outside. The paper's printed
// formula has D1 and D2 swapped; this is the behaviour its text describes.
SupportGeometry support_geometry(const SupportPolygon& polygon, const Vec2& com_xy);

}  // namespace jointly
