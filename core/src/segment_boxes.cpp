#include <jointly/core/segment_boxes.hpp>

namespace jointly {

SegmentBoxes::SegmentBoxes(const std::vector<Vec3>& points) {
  if (points.size() < 2) return;
  nodes_.reserve(points.size());  // fewer nodes than segments: every leaf holds two or more
  build(points, 1, static_cast<int>(points.size()) - 1);
  // A computed nearest point is within a few ulps of its segment: a nanometre per metre of the
  // coordinates' size is far more than that, and far less than any distance that matters.
  double extent = 0;
  for (const Vec3& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  slack_ = 1e-9 * (1 + extent);
}

int SegmentBoxes::build(const std::vector<Vec3>& points, int first, int last) {
  const int index = static_cast<int>(nodes_.size());
  Node n{points[static_cast<std::size_t>(first - 1)], points[static_cast<std::size_t>(first - 1)], first, last, -1};
  for (int k = first; k <= last; ++k) {
    n.low = n.low.cwiseMin(points[static_cast<std::size_t>(k)]);
    n.high = n.high.cwiseMax(points[static_cast<std::size_t>(k)]);
  }
  nodes_.push_back(n);
  if (last - first + 1 > kLeafSegments) {
    const int middle = first + (last - first + 1) / 2;  // the first half: first..middle - 1
    build(points, first, middle - 1);
    const int second = build(points, middle, last);
    nodes_[static_cast<std::size_t>(index)].second = second;
  }
  return index;
}

}  // namespace jointly
