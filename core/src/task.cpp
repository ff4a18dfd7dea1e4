#include <jointly/core/task.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace jointly {

std::size_t sample_count(double length, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("sample_count: the spacing must be positive");
  // A length that is a whole number of spacings up to rounding (0.6 / 0.2 = 2.9999999999999996
  // or 3.0000000000000004) gets that number of pieces, not one more.
  return static_cast<std::size_t>(std::ceil(length / spacing * (1 - 1e-12))) + 1;
}

double polyline_length(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
  return length;
}

std::vector<Vec3> sample_polyline(const std::vector<Vec3>& points, double spacing) {
  if (points.empty()) throw std::invalid_argument("sample_polyline: no points");
  const double length = polyline_length(points);
  const std::size_t pieces = sample_count(length, spacing) - 1;
  std::vector<Vec3> samples{points.front()};
  std::size_t segment = 1;   // the segment points[segment - 1] -> points[segment] being walked
  double walked = 0;         // arc length at the start of that segment
  for (std::size_t k = 1; k < pieces; ++k) {
    const double s = length * static_cast<double>(k) / static_cast<double>(pieces);
    double piece = (points[segment] - points[segment - 1]).norm();
    while (walked + piece < s && segment + 1 < points.size()) {
      walked += piece;
      ++segment;
      piece = (points[segment] - points[segment - 1]).norm();
    }
    const double along = piece > 0 ? std::min(1.0, (s - walked) / piece) : 0.0;
    samples.push_back(points[segment - 1] + along * (points[segment] - points[segment - 1]));
  }
  if (pieces > 0) samples.push_back(points.back());
  return samples;
}

namespace {

// Where the circle starts: the in-plane direction nearest world z, or world x when the plane is
// horizontal (z has no in-plane part).
Vec3 circle_start_direction(const Vec3& unit_normal) {
  for (const Vec3& axis : std::array<Vec3, 2>{Vec3::UnitZ(), Vec3::UnitX()}) {
    const Vec3 in_plane = axis - axis.dot(unit_normal) * unit_normal;
    if (in_plane.norm() > 1e-6) return in_plane.normalized();
  }
  return Vec3::UnitY();  // unreachable: z and x are never both along one normal
}

}  // namespace

std::vector<Vec3> sample_circle(const Vec3& centre, const Vec3& normal, double radius, double spacing) {
  if (!(normal.norm() > 0)) throw std::invalid_argument("sample_circle: zero normal");
  const Vec3 n = normal.normalized();
  const Vec3 u = circle_start_direction(n), v = n.cross(u);
  const std::size_t pieces = sample_count(2 * std::numbers::pi * radius, spacing) - 1;
  std::vector<Vec3> samples;
  for (std::size_t k = 0; k < pieces; ++k) {
    const double angle = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(pieces);
    samples.push_back(centre + radius * (std::cos(angle) * u + std::sin(angle) * v));
  }
  samples.push_back(samples.empty() ? Vec3(centre + radius * u) : samples.front());
  return samples;
}

}  // namespace jointly
