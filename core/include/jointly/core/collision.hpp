// Collision geometry: the shapes of a robot's bodies and of obstacles, and the distance between
// two shapes with its witness points, computed in closed form (no iteration, no tolerance).
//
// Shapes are convex: spheres, capsules (a segment swept by a sphere), boxes and, for obstacles
// only, half-spaces (a table top, a wall, the floor). A body's shapes are given in its frame;
// transformed() puts one in the world frame, where every distance is computed.
//
// Why closed forms rather than GJK (which FCL uses for most pairs): the robot is mostly capsules,
// and the distance between two capsules, or a capsule and a sphere, is that of two segments (or a
// segment and a point) less the radii, a handful of dot products; a half-space only needs the
// shape's lowest point along its normal; a point or segment against a box needs the box's face
// and edge features, a fixed, small amount of work. Each is exact to rounding and takes the same
// time every cycle, where GJK iterates to a tolerance. A segment against a box works in the box's
// coordinates and measures only the edges whose bounding boxes are nearer than its ends already
// are. Box-box is the costly pair (16 vertex-box and 144 edge-edge tests); robots here do not
// carry boxes in their hot pairs. The controller skips most pairs altogether with a bounding-sphere
// lower bound (certainly_beyond, clearance.hpp).
#pragma once

#include <jointly/core/frame.hpp>

#include <string_view>

namespace jointly {

enum class ShapeKind : unsigned char { sphere, capsule, box, half_space };

std::string_view shape_kind_name(ShapeKind kind);

struct Shape {
  ShapeKind kind = ShapeKind::sphere;
  // sphere: its centre; capsule: one end of its segment; box: its centre; half-space: a point of
  // its boundary plane.
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();          // capsule: the other end of its segment
  double radius = 0;              // sphere and capsule, m
  Mat3 axes = Mat3::Identity();   // box: its edge directions, as columns
  Vec3 half_size = Vec3::Zero();  // box: half its edge lengths along its axes, m
  Vec3 normal = Vec3::UnitZ();    // half-space: its outward unit normal; the solid is normal . (x - a) <= 0
};

Shape sphere(const Vec3& centre, double radius);
Shape capsule(const Vec3& a, const Vec3& b, double radius);
Shape box(const Vec3& centre, const Mat3& axes, const Vec3& half_size);
Shape half_space(const Vec3& point, const Vec3& outward_normal);

// The shape s (given in the child coordinates of f) in f's parent coordinates. Only the fields its
// kind uses are moved (a box's axes, a capsule's second end, a half-space's normal); the others
// keep their values from s.
Shape transformed(const Frame& f, const Shape& s);

// A sphere enclosing a shape, for a cheap lower bound of a distance: two shapes are at least
// |c1 - c2| - r1 - r2 apart. A half-space has none (infinite radius).
struct BoundingSphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
};
BoundingSphere bounding_sphere(const Shape& s);

// True when the shapes the two spheres enclose are certainly further apart than `distance`
// (their lower bound exceeds it by more than rounding could account for: 1e-9 m), so that their
// exact distance need not be computed. One comparison of squares, no square root.
bool certainly_beyond(const BoundingSphere& first, const BoundingSphere& second, double distance);

// The lower bound |c1 - c2| - r1 - r2 of the distance between the shapes the spheres enclose.
double distance_bound(const BoundingSphere& first, const BoundingSphere& second);

// How two shapes stand to each other. `distance` is their clearance when they are apart; it is
// negative when they overlap: the exact penetration depth for spheres, capsules and half-spaces
// against anything, and for two boxes; for a sphere or capsule against a box, the depth of the
// segment's deepest end (0 when the segment crosses the box with both ends outside), so a lower
// bound of the depth that is continuous through contact. `on_first` and `on_second` are the
// witness points on the two surfaces (at their closest when apart), `normal` the unit direction in
// which moving the first shape away from the second increases the distance fastest
// ((on_first - on_second) / distance when apart).
struct Proximity {
  double distance = 0;
  Vec3 on_first = Vec3::Zero(), on_second = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

// Any pair but two half-spaces (std::invalid_argument).
Proximity proximity(const Shape& first, const Shape& second);

// Closest points of the segments [p1, q1] and [p2, q2] (either may be a point): the parameters
// s, t in [0, 1] of p1 + s (q1 - p1) and p2 + t (q2 - p2).
struct SegmentParameters {
  double s = 0, t = 0;
};
SegmentParameters closest_on_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

}  // namespace jointly
