// Bounding boxes over a polyline's segments, for finding the segment nearest to a point without
// measuring every one: what following a path of thousands of waypoints, and judging a hand's
// deviation from it, take in each cycle.
//
// The segments are halved in the polyline's order down to leaves of at most kLeafSegments: a
// piece of a continuous path is a compact piece of space, so its box is tight. A search measures
// a segment only when its box is within the nearest distance found so far (plus room for
// rounding: no segment whose own computed distance is at most that one is passed over), so it
// ends with the same smallest distance, and finds every segment at that distance, as measuring
// every segment in turn would. The tree is built once; a search allocates nothing.
#pragma once

#include <jointly/core/frame.hpp>

#include <algorithm>
#include <vector>

namespace jointly {

class SegmentBoxes {
 public:
  static constexpr int kLeafSegments = 4;

  SegmentBoxes() = default;
  // Segment k (1 <= k < points.size()) runs from points[k - 1] to points[k].
  explicit SegmentBoxes(const std::vector<Vec3>& points);

  // Calls measure(k) for the segments k in [first, last] (first >= 1, last < the number of
  // points) that may be nearer to p than `nearest` (m) or than any measure(k) returned before, and
  // returns the smallest of `nearest` and what measure returned. measure(k) returns a distance (m)
  // from p to a point of segment k, as computed by the caller; the caller keeps which segment it
  // was (ties between segments reach it in no particular order).
  template <class Measure>
  double search(const Vec3& p, int first, int last, double nearest, Measure&& measure) const;

 private:
  // Segments first..last of the points in low..high; an inner node's children are the next node
  // and node `second`.
  struct Node {
    Vec3 low, high;
    int first = 0, last = 0, second = -1;
  };
  static constexpr int kMaxDepth = 64;  // halving: a tree over any vector's segments is shallower

  int build(const std::vector<Vec3>& points, int first, int last);
  // Whether a box at squared distance `box2` may hold a point at `nearest` or nearer.
  bool within(double box2, double nearest) const {
    const double bound = nearest * (1 + 1e-9) + slack_;
    return !(box2 > bound * bound);
  }

  std::vector<Node> nodes_;
  double slack_ = 0;  // m: how far rounding may put a computed nearest point outside its box
};

// Squared distance from p to the box [low, high] (0 inside it).
inline double box_squared_distance(const Vec3& p, const Vec3& low, const Vec3& high) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({low[k] - p[k], p[k] - high[k], 0.0});
    d2 += d * d;
  }
  return d2;
}

template <class Measure>
double SegmentBoxes::search(const Vec3& p, int first, int last, double nearest, Measure&& measure) const {
  if (nodes_.empty() || first > last) return nearest;
  int stack[kMaxDepth + 1];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    const Node& n = nodes_[static_cast<std::size_t>(index)];
    if (n.last < first || n.first > last || !within(box_squared_distance(p, n.low, n.high), nearest)) continue;
    if (n.second < 0) {
      for (int k = std::max(first, n.first); k <= std::min(last, n.last); ++k) nearest = std::min(nearest, measure(k));
      continue;
    }
    // The nearer child is searched first (pushed last), so that the other is more often passed over.
    const int one = index + 1, other = n.second;
    const Node &a = nodes_[static_cast<std::size_t>(one)], &b = nodes_[static_cast<std::size_t>(other)];
    const bool one_nearer = box_squared_distance(p, a.low, a.high) <= box_squared_distance(p, b.low, b.high);
    stack[top++] = one_nearer ? other : one;
    stack[top++] = one_nearer ? one : other;
  }
  return nearest;
}

}  // namespace jointly
