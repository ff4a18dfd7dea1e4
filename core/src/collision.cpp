#include <jointly/core/collision.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jointly {
namespace {

// Below this squared length a segment is a point, and a distance has no direction.
constexpr double kDegenerate = 1e-24;

bool is_round(const Shape& s) { return s.kind == ShapeKind::sphere || s.kind == ShapeKind::capsule; }
// The segment a round shape sweeps its radius along (a point for a sphere).
Vec3 segment_end(const Shape& s) { return s.kind == ShapeKind::capsule ? s.b : s.a; }

Proximity swapped(Proximity p) {
  std::swap(p.on_first, p.on_second);
  p.normal = -p.normal;
  return p;
}

// The closest points of two cores (segments, points or a box), before the radii are taken off.
Proximity between_points(const Vec3& on_first, const Vec3& on_second) {
  const Vec3 gap = on_first - on_second;
  const double d = gap.norm();
  return {d, on_first, on_second, d * d > kDegenerate ? Vec3(gap / d) : Vec3::UnitZ()};
}

Proximity segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const SegmentParameters st = closest_on_segments(p1, q1, p2, q2);
  return between_points(p1 + st.s * (q1 - p1), p2 + st.t * (q2 - p2));
}

// p in the box's own coordinates (centre at 0, edges along the axes).
Vec3 in_box_frame(const Shape& box, const Vec3& p) { return box.axes.transpose() * (p - box.a); }

// A point against a box, signed: inside, minus the distance to the nearest face, the witness on
// that face and the normal out through it. `local` is p in the box's coordinates.
Proximity point_box(const Vec3& p, const Vec3& local, const Shape& box) {
  const Vec3 clamped = local.cwiseMax(-box.half_size).cwiseMin(box.half_size);
  if (clamped != local) return between_points(p, box.a + box.axes * clamped);
  int face = 0;
  Eigen::Array3d depth = box.half_size.array() - local.array().abs();
  depth.minCoeff(&face);
  Vec3 on_face = local;
  const double side = local[face] >= 0 ? 1.0 : -1.0;
  on_face[face] = side * box.half_size[face];
  return {-depth[face], p, box.a + box.axes * on_face, side * box.axes.col(face)};
}

Proximity point_box(const Vec3& p, const Shape& box) { return point_box(p, in_box_frame(box, p), box); }

Vec3 box_corner(const Shape& box, int k) {
  const Vec3 sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
  return box.a + box.axes * sign.cwiseProduct(box.half_size);
}

// The 12 edges of a box as pairs of corner indices: corners k and k + 2^axis.
template <class Visit>
void for_each_edge(const Shape& box, Visit visit) {
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 8; ++k)
      if (!(k & (1 << axis))) visit(box_corner(box, k), box_corner(box, k | (1 << axis)));
}

// Where the segment [p, q] enters the box, if it meets it (slab test in the box frame, where the
// segment is [lp, lq]).
bool segment_meets_box(const Vec3& p, const Vec3& q, const Vec3& lp, const Vec3& lq, const Shape& box, Vec3& entry,
                       Vec3& entry_normal) {
  // Most segments are off to one side of the box: no divisions for them.
  if ((lp.cwiseMin(lq).array() > box.half_size.array()).any() || (lp.cwiseMax(lq).array() < -box.half_size.array()).any())
    return false;
  const Vec3 d = lq - lp;
  double t_in = 0, t_out = 1;
  int face = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (std::abs(lp[k]) > box.half_size[k]) return false;
      continue;
    }
    double t0 = (-box.half_size[k] - lp[k]) / d[k], t1 = (box.half_size[k] - lp[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_in) {
      t_in = t0;
      face = k;
    }
    t_out = std::min(t_out, t1);
    if (t_in > t_out) return false;
  }
  entry = p + t_in * (q - p);
  entry_normal = (d[face] > 0 ? -1.0 : 1.0) * box.axes.col(face);
  return true;
}

// How far x is from the interval [low, high] (0 inside it).
double gap_to(double x, double low, double high) { return std::max({0.0, low - x, x - high}); }

// Lowers `best` to the closest pair of the segment [lp, lq] and the box's 12 edges, all in the
// box's coordinates, where the edges lie along the axes; true if it did. An edge whose bounding box
// is at least `best` away from the segment's is not measured: two sets are at least as far apart
// as their bounding boxes.
bool nearer_edge(const Vec3& lp, const Vec3& lq, const Vec3& half, Proximity& best) {
  const Vec3 low = lp.cwiseMin(lq), high = lp.cwiseMax(lq);
  bool improved = false;
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    const double along = gap_to(0.0, low[axis] - half[axis], high[axis] + half[axis]);
    for (const double si : {-1.0, 1.0})
      for (const double sj : {-1.0, 1.0}) {
        const double gi = gap_to(si * half[i], low[i], high[i]), gj = gap_to(sj * half[j], low[j], high[j]);
        if (along * along + gi * gi + gj * gj >= best.distance * best.distance) continue;
        Vec3 e0, e1;
        e0[axis] = -half[axis];
        e1[axis] = half[axis];
        e0[i] = e1[i] = si * half[i];
        e0[j] = e1[j] = sj * half[j];
        const Proximity at_edge = segment_segment(lp, lq, e0, e1);
        if (at_edge.distance < best.distance) {
          best = at_edge;
          improved = true;
        }
      }
  }
  return improved;
}

// A segment (or a point) against a box. Apart: the closest pair is an end against the box or the
// segment against one of the box's edges (a segment parallel to a face is as close at an end or
// at an edge). Overlapping: the deeper end, or 0 where the segment crosses the box. The edges are
// measured in the box's coordinates, where they need no transform.
Proximity segment_box(const Vec3& p, const Vec3& q, const Shape& box) {
  const Vec3 lp = in_box_frame(box, p), lq = in_box_frame(box, q);
  Proximity best = point_box(p, lp, box);
  const Proximity at_q = point_box(q, lq, box);
  if (at_q.distance < best.distance) best = at_q;
  if (best.distance <= 0) return best;
  Vec3 entry, entry_normal;
  if (segment_meets_box(p, q, lp, lq, box, entry, entry_normal)) return {0.0, entry, entry, entry_normal};
  if (nearer_edge(lp, lq, box.half_size, best)) {
    best.on_first = box.a + box.axes * best.on_first;
    best.on_second = box.a + box.axes * best.on_second;
    best.normal = box.axes * best.normal;
  }
  return best;
}

// Separating-axis test of two boxes: the largest separation of their projections over the 15
// axes (face normals of either, cross products of an edge of each), positive iff they are apart,
// and for overlapping boxes minus the penetration depth. `axis` points from `second` to `first`.
double box_separation(const Shape& first, const Shape& second, Vec3& axis) {
  const Vec3 centres = first.a - second.a;
  double best = -std::numeric_limits<double>::infinity();
  auto test = [&](Vec3 l) {
    const double length = l.norm();
    if (length < 1e-9) return;  // parallel edges: their cross product is no axis
    l /= length;
    const double extent = (first.axes.transpose() * l).cwiseAbs().dot(first.half_size) +
                          (second.axes.transpose() * l).cwiseAbs().dot(second.half_size);
    const double along = l.dot(centres);
    if (std::abs(along) - extent > best) {
      best = std::abs(along) - extent;
      axis = along >= 0 ? l : Vec3(-l);
    }
  };
  for (int k = 0; k < 3; ++k) test(first.axes.col(k));
  for (int k = 0; k < 3; ++k) test(second.axes.col(k));
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) test(first.axes.col(j).cross(second.axes.col(k)));
  return best;
}

// The point of a box furthest against `direction`.
Vec3 box_support(const Shape& box, const Vec3& direction) {
  Vec3 sign;
  for (int k = 0; k < 3; ++k) sign[k] = box.axes.col(k).dot(direction) > 0 ? -1.0 : 1.0;
  return box.a + box.axes * sign.cwiseProduct(box.half_size);
}

// Two boxes. Apart: the closest pair is a corner of one against the other box, or an edge of
// each. Overlapping: the separating-axis depth along its axis.
Proximity box_box(const Shape& first, const Shape& second) {
  Vec3 axis;
  const double separation = box_separation(first, second, axis);
  if (separation <= 0) {
    const Vec3 deepest = box_support(first, axis);
    return {separation, deepest, deepest - separation * axis, axis};
  }
  Proximity best{std::numeric_limits<double>::infinity()};
  for (int k = 0; k < 8; ++k) {
    const Proximity of_first = point_box(box_corner(first, k), second);
    if (of_first.distance < best.distance) best = of_first;
    const Proximity of_second = point_box(box_corner(second, k), first);
    if (of_second.distance < best.distance) best = swapped(of_second);
  }
  for_each_edge(first, [&](const Vec3& a0, const Vec3& a1) {
    for_each_edge(second, [&](const Vec3& b0, const Vec3& b1) {
      const Proximity edges = segment_segment(a0, a1, b0, b1);
      if (edges.distance < best.distance) best = edges;
    });
  });
  return best;
}

// A shape against a half-space: its point furthest into the half-space decides.
Proximity shape_half_space(const Shape& s, const Shape& h) {
  const Vec3& n = h.normal;
  Vec3 lowest;
  if (s.kind == ShapeKind::box) {
    lowest = box_support(s, n);
  } else {
    const Vec3 end = segment_end(s);
    lowest = (n.dot(end) < n.dot(s.a) ? end : s.a) - s.radius * n;
  }
  const double d = n.dot(lowest - h.a);
  return {d, lowest, lowest - d * n, n};
}

// Takes the radii off a core proximity: the witness points move onto the surfaces.
Proximity rounded(Proximity core, double first_radius, double second_radius) {
  core.distance -= first_radius + second_radius;
  core.on_first -= first_radius * core.normal;
  core.on_second += second_radius * core.normal;
  return core;
}

}  // namespace

std::string_view shape_kind_name(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::sphere: return "sphere";
    case ShapeKind::capsule: return "capsule";
    case ShapeKind::box: return "box";
    case ShapeKind::half_space: return "half_space";
  }
  return "unknown";
}

Shape sphere(const Vec3& centre, double radius) {
  Shape s;
  s.kind = ShapeKind::sphere;
  s.a = s.b = centre;
  s.radius = radius;
  return s;
}

Shape capsule(const Vec3& a, const Vec3& b, double radius) {
  Shape s;
  s.kind = ShapeKind::capsule;
  s.a = a;
  s.b = b;
  s.radius = radius;
  return s;
}

Shape box(const Vec3& centre, const Mat3& axes, const Vec3& half_size) {
  Shape s;
  s.kind = ShapeKind::box;
  s.a = centre;
  s.axes = axes;
  s.half_size = half_size;
  return s;
}

Shape half_space(const Vec3& point, const Vec3& outward_normal) {
  Shape s;
  s.kind = ShapeKind::half_space;
  s.a = point;
  s.normal = outward_normal;
  return s;
}

Shape transformed(const Frame& f, const Shape& s) {
  // Called for every shape of the robot every cycle: a 3 x 3 product for a capsule would cost
  // more than the capsule's own transform.
  Shape t = s;
  t.a = f.act(s.a);
  switch (s.kind) {
    case ShapeKind::sphere: t.b = t.a; break;
    case ShapeKind::capsule: t.b = f.act(s.b); break;
    case ShapeKind::box: t.axes = f.rotation * s.axes; break;
    case ShapeKind::half_space: t.normal = f.rotation * s.normal; break;
  }
  return t;
}

BoundingSphere bounding_sphere(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::sphere: return {s.a, s.radius};
    case ShapeKind::capsule: return {(s.a + s.b) / 2, (s.b - s.a).norm() / 2 + s.radius};
    case ShapeKind::box: return {s.a, s.half_size.norm()};
    case ShapeKind::half_space: break;
  }
  return {s.a, std::numeric_limits<double>::infinity()};
}

// Distances here are of the order of a metre and exact to about 1e-15 m; the bound is computed
// from the same world shapes with the same rounding, so this margin keeps a pair whose computed
// distance could fall within `distance`.
constexpr double kBoundMargin = 1e-9;

bool certainly_beyond(const BoundingSphere& first, const BoundingSphere& second, double distance) {
  const double reach = first.radius + second.radius + distance + kBoundMargin;
  return (first.centre - second.centre).squaredNorm() > reach * reach;
}

double distance_bound(const BoundingSphere& first, const BoundingSphere& second) {
  return (first.centre - second.centre).norm() - first.radius - second.radius;
}

Proximity proximity(const Shape& first, const Shape& second) {
  if (first.kind == ShapeKind::half_space && second.kind == ShapeKind::half_space)
    throw std::invalid_argument("proximity: two half-spaces");
  if (second.kind == ShapeKind::half_space) return shape_half_space(first, second);
  if (first.kind == ShapeKind::half_space) return swapped(shape_half_space(second, first));
  if (is_round(first) && is_round(second))
    return rounded(segment_segment(first.a, segment_end(first), second.a, segment_end(second)), first.radius, second.radius);
  if (is_round(first)) return rounded(segment_box(first.a, segment_end(first), second), first.radius, 0);
  if (is_round(second)) return swapped(rounded(segment_box(second.a, segment_end(second), first), second.radius, 0));
  return box_box(first, second);
}

SegmentParameters closest_on_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  auto unit = [](double x) { return std::clamp(x, 0.0, 1.0); };
  if (a <= kDegenerate && e <= kDegenerate) return {0, 0};
  if (a <= kDegenerate) return {0, unit(f / e)};
  const double c = d1.dot(r);
  if (e <= kDegenerate) return {unit(-c / a), 0};
  // Both are segments: the closest points of the two lines, s clamped first, then t for that s,
  // then s again for a clamped t (the distance is convex in (s, t), so this lands on the minimum).
  const double b = d1.dot(d2), denominator = a * e - b * b;
  double s = denominator > kDegenerate * a * e ? unit((b * f - c * e) / denominator) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = unit(-c / a);
  } else if (t > 1) {
    t = 1;
    s = unit((b - c) / a);
  }
  return {s, t};
}

}  // namespace jointly
