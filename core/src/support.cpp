#include <jointly/core/support.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jointly {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

Vec2 area_centroid(const std::vector<Vec2>& v) {
  double area2 = 0;
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    area2 += w;
    c += w * (a + b);
  }
  return c / (3 * area2);
}

}  // namespace

SupportPolygon convex_support(std::vector<Vec2> points) {
  // Fewer than three points bound no area: no support polygon, so no balance objective (a robot
  // without soles, e.g. a fixed-base arm).
  if (points.size() < 3) return {};
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  SupportPolygon polygon{hull, Vec2::Zero()};
  if (!polygon.empty()) polygon.centre = area_centroid(polygon.vertices);
  return polygon;
}

SupportGeometry support_geometry(const SupportPolygon& polygon, const Vec2& com_xy) {
  SupportGeometry g;
  g.centre_distance = (com_xy - polygon.centre).norm();
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  const auto& v = polygon.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    if (cross(a, b, com_xy) < 0) inside = false;
    nearest = std::min(nearest, segment_distance(com_xy, a, b));
  }
  g.edge_distance = inside ? nearest : -nearest;
  g.gamma = inside ? nearest / (nearest + g.centre_distance) : 0.0;
  return g;
}

}  // namespace jointly
