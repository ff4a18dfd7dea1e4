// The shape-pair distances of core/collision.hpp against FCL on random poses of every pair kind:
// distance and witness points, apart and overlapping, and a few hand-computed cases.
#include <jointly/core/collision.hpp>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace jointly {
namespace {

constexpr double kTolerance = 1e-9;  // m
// FCL finds a capsule's witness point against a box (and our half-space's box) by GJK on the
// capsule's round support, which converges on the distance (1e-15 here) much faster than on the
// point (about 5e-8): its witness is compared at this tolerance, and ours is checked exactly to
// lie on both surfaces (with the distance within 1e-9 of FCL's, that makes it the closest pair).
constexpr double kGjkWitnessTolerance = 2e-7;  // m

// How far p is from the surface of s (0 on it).
double off_surface(const Vec3& p, const Shape& s) {
  return std::abs(proximity(sphere(p, 0), s).distance);
}

// The same shape as FCL sees it: a geometry in its own frame and that frame in the world.
struct FclShape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
};

FclShape fcl_shape(const Shape& s) {
  FclShape f;
  switch (s.kind) {
    case ShapeKind::sphere:
      f.geometry = std::make_shared<fcl::Sphered>(s.radius);
      f.pose.translation() = s.a;
      break;
    case ShapeKind::capsule: {
      // FCL's capsule lies along its z axis, centred.
      const Vec3 axis = s.b - s.a;
      f.geometry = std::make_shared<fcl::Capsuled>(s.radius, axis.norm());
      f.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
      f.pose.translation() = (s.a + s.b) / 2;
      break;
    }
    case ShapeKind::box:
      f.geometry = std::make_shared<fcl::Boxd>(2 * s.half_size);
      f.pose.linear() = s.axes;
      f.pose.translation() = s.a;
      break;
    case ShapeKind::half_space:
      f.geometry = std::make_shared<fcl::Halfspaced>(s.normal, s.normal.dot(s.a));
      break;
  }
  return f;
}

// FCL computes no distance to a half-space; for shapes apart from one, a box 4 m wide and 2 m
// thick whose top face is the half-space's boundary, centred under the shape, is the same thing.
Shape half_space_as_box(const Shape& h, const Vec3& above) {
  const Mat3 axes = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), h.normal).toRotationMatrix();
  const Vec3 foot = above - h.normal.dot(above - h.a) * h.normal;
  return box(foot - 1.0 * h.normal, axes, Vec3(2, 2, 1));
}

struct FclDistance {
  double distance;
  Vec3 on_first, on_second;
};

FclDistance fcl_distance(const Shape& first, const Shape& second) {
  const FclShape a = fcl_shape(first), b = fcl_shape(second);
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-14;
  fcl::DistanceResultd result;
  fcl::distance(a.geometry.get(), a.pose, b.geometry.get(), b.pose, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

bool fcl_overlap(const Shape& first, const Shape& second, double* depth = nullptr) {
  const FclShape a = fcl_shape(first), b = fcl_shape(second);
  fcl::CollisionRequestd request(1, depth != nullptr);
  fcl::CollisionResultd result;
  fcl::collide(a.geometry.get(), a.pose, b.geometry.get(), b.pose, request, result);
  if (depth && result.isCollision()) *depth = result.getContact(0).penetration_depth;
  return result.isCollision();
}

class RandomShapes {
 public:
  explicit RandomShapes(unsigned seed) : rng_(seed) {}

  Shape make(ShapeKind kind) {
    switch (kind) {
      case ShapeKind::sphere: return sphere(point(), size());
      case ShapeKind::capsule: {
        const Vec3 a = point();
        return capsule(a, a + 0.4 * unit(), size());
      }
      case ShapeKind::box: return box(point(), rotation(), Vec3(size(), size(), size()));
      case ShapeKind::half_space: return half_space(point(), unit());
    }
    return {};
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Vec3 point() { return Vec3(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5)); }
  double size() { return uniform(0.02, 0.2); }
  Vec3 unit() {
    Vec3 v;
    do v = point(); while (v.norm() < 0.1);
    return v.normalized();
  }
  Mat3 rotation() { return Eigen::Quaterniond::UnitRandom().toRotationMatrix(); }  // Eigen's own rand()
  std::mt19937 rng_;
};

struct PairKind {
  ShapeKind first, second;
};

std::string pair_name(const PairKind& k) {
  return std::string(shape_kind_name(k.first)) + "-" + std::string(shape_kind_name(k.second));
}

class ShapePairs : public ::testing::TestWithParam<PairKind> {};

TEST_P(ShapePairs, DistanceAndWitnessPointsMatchFclWhereApart) {
  const PairKind kind = GetParam();
  RandomShapes shapes(20261214u + static_cast<unsigned>(kind.first) * 7 + static_cast<unsigned>(kind.second));
  std::srand(1);  // Eigen's random rotations
  int apart = 0;
  for (int trial = 0; trial < 400 && apart < 100; ++trial) {
    const Shape first = shapes.make(kind.first), second = shapes.make(kind.second);
    const Proximity p = proximity(first, second);
    if (p.distance < 1e-3) continue;  // touching or overlapping: the next test
    const FclDistance f = kind.second == ShapeKind::half_space
                              ? fcl_distance(first, half_space_as_box(second, p.on_first))
                              : fcl_distance(first, second);
    ++apart;
    const std::string what = pair_name(kind) + " trial " + std::to_string(trial);
    const bool gjk_on_capsule = (kind.first == ShapeKind::capsule || kind.second == ShapeKind::capsule) &&
                                (kind.first == ShapeKind::box || kind.second == ShapeKind::box || kind.second == ShapeKind::half_space);
    const double witness_tolerance = gjk_on_capsule ? kGjkWitnessTolerance : kTolerance;
    EXPECT_NEAR(p.distance, f.distance, kTolerance) << what;
    EXPECT_LT((p.on_first - f.on_first).norm(), witness_tolerance) << what;
    EXPECT_LT((p.on_second - f.on_second).norm(), witness_tolerance) << what;
    EXPECT_LT(off_surface(p.on_first, first), 1e-12) << what;
    if (kind.second != ShapeKind::half_space) {
      EXPECT_LT(off_surface(p.on_second, second), 1e-12) << what;
    }
    EXPECT_NEAR((p.on_first - p.on_second).norm(), p.distance, kTolerance) << what;
    EXPECT_LT((p.normal - (p.on_first - p.on_second) / p.distance).norm(), 1e-9) << what;
  }
  EXPECT_GE(apart, 60) << pair_name(kind);
}

TEST_P(ShapePairs, OverlapIsNegativeExactlyWhereFclFindsContact) {
  const PairKind kind = GetParam();
  RandomShapes shapes(7u + static_cast<unsigned>(kind.first) * 7 + static_cast<unsigned>(kind.second));
  int overlapping = 0, apart = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Shape first = shapes.make(kind.first), second = shapes.make(kind.second);
    const Proximity p = proximity(first, second);
    if (std::abs(p.distance) < 1e-6) continue;  // grazing: either answer is right
    double depth = 0;
    const bool overlap = fcl_overlap(first, second, &depth);
    EXPECT_EQ(p.distance < 0, overlap) << pair_name(kind) << " trial " << trial << " distance " << p.distance;
    (overlap ? overlapping : apart)++;
    // Against a half-space the depth is exact, and FCL computes it.
    if (overlap && kind.second == ShapeKind::half_space) {
      EXPECT_NEAR(-p.distance, depth, kTolerance) << pair_name(kind) << " trial " << trial;
    }
  }
  EXPECT_GT(overlapping, 10) << pair_name(kind);
  EXPECT_GT(apart, 10) << pair_name(kind);
}

// The cull's bound (bounding_sphere, distance_bound, certainly_beyond) against FCL's distance: never
// above it, and a pair said to be beyond a distance is beyond it. Against a half-space there is no
// bound: never culled.
TEST_P(ShapePairs, BoundingSpheresBoundTheDistanceFromBelow) {
  const PairKind kind = GetParam();
  RandomShapes shapes(99u + static_cast<unsigned>(kind.first) * 7 + static_cast<unsigned>(kind.second));
  std::srand(2);
  constexpr double influence = 0.06;
  int beyond = 0, within = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Shape first = shapes.make(kind.first), second = shapes.make(kind.second);
    const BoundingSphere a = bounding_sphere(first), b = bounding_sphere(second);
    const bool culled = certainly_beyond(a, b, influence);
    if (kind.second == ShapeKind::half_space) {
      EXPECT_FALSE(culled) << pair_name(kind);
      continue;
    }
    if (fcl_overlap(first, second)) {
      EXPECT_FALSE(culled) << pair_name(kind) << " trial " << trial;
      EXPECT_LE(distance_bound(a, b), 0) << pair_name(kind) << " trial " << trial;
      ++within;
      continue;
    }
    const double exact = fcl_distance(first, second).distance;
    EXPECT_LE(distance_bound(a, b), exact + kTolerance) << pair_name(kind) << " trial " << trial;
    if (culled) {
      EXPECT_GT(exact, influence) << pair_name(kind) << " trial " << trial;
    }
    (culled ? beyond : within)++;
  }
  if (kind.second != ShapeKind::half_space) {
    EXPECT_GT(beyond, 10) << pair_name(kind);  // not vacuous, either way
    EXPECT_GT(within, 10) << pair_name(kind);
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, ShapePairs,
    ::testing::Values(PairKind{ShapeKind::sphere, ShapeKind::sphere}, PairKind{ShapeKind::sphere, ShapeKind::capsule},
                      PairKind{ShapeKind::capsule, ShapeKind::sphere}, PairKind{ShapeKind::capsule, ShapeKind::capsule},
                      PairKind{ShapeKind::sphere, ShapeKind::box}, PairKind{ShapeKind::box, ShapeKind::sphere},
                      PairKind{ShapeKind::capsule, ShapeKind::box}, PairKind{ShapeKind::box, ShapeKind::capsule},
                      PairKind{ShapeKind::box, ShapeKind::box}, PairKind{ShapeKind::sphere, ShapeKind::half_space},
                      PairKind{ShapeKind::capsule, ShapeKind::half_space}, PairKind{ShapeKind::box, ShapeKind::half_space}),
    [](const ::testing::TestParamInfo<PairKind>& info) {
      std::string name = pair_name(info.param);
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

TEST(Proximity, HandComputedCases) {
  // Two parallel capsules 1 m apart along y, radii 0.1 and 0.2: 0.7 m of clearance.
  const Proximity caps = proximity(capsule(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.1), capsule(Vec3(0, 1, 0.5), Vec3(0, 1, 2), 0.2));
  EXPECT_NEAR(caps.distance, 0.7, 1e-15);
  EXPECT_NEAR(caps.on_first.y(), 0.1, 1e-15);
  EXPECT_NEAR(caps.on_second.y(), 0.8, 1e-15);
  // A sphere of radius 0.1 whose centre is 0.05 below a table top at z = 0.7: 0.15 deep.
  const Proximity under = proximity(sphere(Vec3(0.3, 0, 0.65), 0.1), half_space(Vec3(0, 0, 0.7), Vec3(0, 0, 1)));
  EXPECT_NEAR(under.distance, -0.15, 1e-15);
  // A point 0.3 beyond a box corner (1, 1, 1) along the diagonal.
  const Proximity corner = proximity(sphere(Vec3::Constant(1 + 0.3 / std::sqrt(3.0)), 0), box(Vec3::Zero(), Mat3::Identity(), Vec3::Ones()));
  EXPECT_NEAR(corner.distance, 0.3, 1e-15);
  EXPECT_LT((corner.on_second - Vec3::Ones()).norm(), 1e-15);
  // Two unit boxes 0.5 apart face to face, then 0.25 into each other.
  const Mat3 i = Mat3::Identity();
  EXPECT_NEAR(proximity(box(Vec3(2.5, 0.3, 0), i, Vec3::Ones()), box(Vec3::Zero(), i, Vec3::Ones())).distance, 0.5, 1e-15);
  EXPECT_NEAR(proximity(box(Vec3(1.75, 0.3, 0), i, Vec3::Ones()), box(Vec3::Zero(), i, Vec3::Ones())).distance, -0.25, 1e-15);
  EXPECT_THROW(proximity(half_space(Vec3::Zero(), Vec3::UnitZ()), half_space(Vec3::Zero(), Vec3::UnitX())), std::invalid_argument);
}

}  // namespace
}  // namespace jointly
