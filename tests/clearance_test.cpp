// The clearance objective (core/clearance.hpp): every agent's gradient against central finite
// differences of the true clearance energy, the self-collision pairs of HRP-2, its envelope.
#include "support/random_posture.hpp"

#include <jointly/core/clearance.hpp>
#include <jointly/robots/robot.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace jointly {
namespace {

class Hrp2Clearance : public ::testing::Test {
 protected:
  Robot robot = load_robot("hrp2");
  std::mt19937 rng{20261214};

  Data kinematics(const Eigen::VectorXd& q) const {
    Data data = make_data(robot.model);
    set_configuration(robot.model, data, q);
    forward_kinematics(robot.model, data);
    return data;
  }

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

  // Obstacles of every kind around where the right arm works.
  std::vector<Shape> random_obstacles() {
    auto near = [this] { return Vec3(uniform(0.1, 0.5), uniform(-0.6, 0.2), uniform(0.3, 1.2)); };
    return {sphere(near(), uniform(0.03, 0.1)), capsule(near(), near(), uniform(0.02, 0.06)),
            box(near(), Eigen::Quaterniond::UnitRandom().toRotationMatrix(), Vec3(uniform(0.02, 0.1), uniform(0.02, 0.1), uniform(0.02, 0.1))),
            half_space(Vec3(0, 0, uniform(0.05, 0.3)), Vec3::UnitZ()), half_space(Vec3(uniform(0.3, 0.6), 0, 0), -Vec3::UnitX())};
  }
};

TEST_F(Hrp2Clearance, EveryAgentsGradientMatchesFiniteDifferencesOfTheTrueClearance) {
  const Model& model = robot.model;
  ClearanceOptions options;
  options.self_collision = true;
  options.influence = 0.25;  // wide, so that most postures have many pairs within it
  constexpr double h = 1e-6;
  std::srand(3);
  int compared = 0, nonzero = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = testing::random_posture(model, rng);
    ClearanceData c = make_clearance_data(model);
    c.obstacles = random_obstacles();
    const Data data = kinematics(q);
    sense_clearance(model, robot.collision, options, data, c);
    // Inside a box the clearance of a capsule is flat (collision.hpp) while the agents are still
    // pushed out: no derivative to compare. Apart, and into capsules and half-spaces, there is.
    const bool in_box = std::any_of(c.world_shapes.begin(), c.world_shapes.end(), [&](const Shape& s) {
      return proximity(s, c.obstacles[2]).distance < 0;
    });
    if (in_box) continue;
    for (int i = 0; i < model.size(); ++i) {
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const double fd = (clearance_energy(model, robot.collision, options, c.obstacles, kinematics(plus)) -
                         clearance_energy(model, robot.collision, options, c.obstacles, kinematics(minus))) / (2 * h);
      const double scale = std::max(std::abs(fd), 1e-3);
      EXPECT_LT(std::abs(c.gradient[i] - fd) / scale, 1e-6)
          << model.joints[i].name << " at trial " << trial << ": agent " << c.gradient[i] << ", finite difference " << fd;
      ++compared;
      nonzero += std::abs(fd) > 1e-3;
    }
  }
  EXPECT_GE(compared, 30 * model.size());
  EXPECT_GT(nonzero, compared / 4);  // not vacuous
}

// The cull leaves out only pairs that cannot be within the influence distance: with and without
// it, the same lambda and gradient bit for bit, and the same smallest clearances wherever they are
// below the influence distance (beyond it, a lower bound that is not below it).
TEST_F(Hrp2Clearance, CullChangesNothingWithinTheInfluenceDistance) {
  const Model& model = robot.model;
  std::srand(4);
  int near = 0, far = 0, bounded = 0;
  auto compare = [&](double with_cull, double exact, double influence, const std::string& what) {
    if (exact < influence) {
      EXPECT_EQ(with_cull, exact) << what;
      ++near;
    } else {
      EXPECT_LE(with_cull, exact) << what;
      EXPECT_GE(with_cull, influence) << what;
      ++far;
      bounded += with_cull < exact;
    }
  };
  for (int trial = 0; trial < 200; ++trial) {
    ClearanceOptions culling;
    culling.self_collision = trial % 2 == 0;
    culling.influence = trial % 3 == 0 ? 0.12 : 0.06;
    ClearanceOptions exact = culling;
    exact.cull = false;
    // Random postures, and half-sitting with the arms moved only, where most pairs are far.
    Eigen::VectorXd q = testing::random_posture(model, rng);
    if (trial % 4 == 1) {
      const Eigen::VectorXd random = q;
      q = posture(robot, robot.start_posture);
      for (int i = 0; i < model.size(); ++i)
        if (model.joints[i].name.find("ARM") != std::string::npos) q[i] = random[i];
    }
    const Data data = kinematics(q);
    ClearanceData with = make_clearance_data(model), without = make_clearance_data(model);
    with.obstacles = without.obstacles = random_obstacles();
    sense_clearance(model, robot.collision, culling, data, with);
    sense_clearance(model, robot.collision, exact, data, without);
    const std::string what = "trial " + std::to_string(trial);
    EXPECT_EQ(with.priority, without.priority) << what;
    for (int i = 0; i < model.size(); ++i) EXPECT_EQ(with.gradient[i], without.gradient[i]) << what << " agent " << i;
    compare(with.min_obstacle, without.min_obstacle, culling.influence, what + " obstacles");
    if (culling.self_collision) compare(with.min_self, without.min_self, culling.influence, what + " self");
  }
  EXPECT_GT(near, 50);  // not vacuous: both sides of the influence distance, and culled pairs
  EXPECT_GT(far, 50);
  EXPECT_GT(bounded, 20);
}

TEST_F(Hrp2Clearance, SelfCollisionGradientsOfCommonAncestorsCancel) {
  // Only self pairs, no obstacle, and no shape on the right foot: the right ankle's joints carry
  // every other body (the tree is rooted at the right foot), so they move the rest rigidly and no
  // pair's clearance changes with them. Each pair's f and -f must cancel in their messages.
  const Model& model = robot.model;
  ClearanceOptions options;
  options.self_collision = true;
  options.influence = 0.25;
  CollisionModel off_the_root = robot.collision;
  std::erase_if(off_the_root.shapes, [](const BodyShape& s) { return s.body < 0; });
  const Data data = kinematics(posture(robot, "half-sitting"));
  off_the_root.self_pairs = self_collision_pairs(model, data, off_the_root.shapes, {});
  ClearanceData c = make_clearance_data(model);
  sense_clearance(model, off_the_root, options, data, c);
  ASSERT_GT(c.gradient.cwiseAbs().maxCoeff(), 1e-3);
  int carriers = 0;
  for (int i = 0; i < model.size(); ++i) {
    const bool carries_all = std::all_of(off_the_root.shapes.begin(), off_the_root.shapes.end(), [&](const BodyShape& s) {
      return s.body >= i && s.body < model.joints[i].subtree_end;
    });
    if (!carries_all) continue;
    ++carriers;
    EXPECT_NEAR(c.gradient[i], 0.0, 1e-12) << model.joints[i].name;
  }
  EXPECT_EQ(carriers, 2);  // RLEG_JOINT5 and RLEG_JOINT4
}

TEST_F(Hrp2Clearance, SelfCollisionPairsLeaveOutAdjacentTouchingAndExcludedBodies) {
  const Model& model = robot.model;
  const CollisionModel& col = robot.collision;
  const Data data = kinematics(posture(robot, robot.start_posture));
  ASSERT_GE(col.shapes.size(), 16u);
  EXPECT_GT(col.self_pairs.size(), 60u);
  auto parent = [&model](int b) { return b < 0 ? -2 : model.joints[b].parent; };
  auto link_of = [&col](int k) { return col.shapes[k].link; };
  for (const auto& [j, k] : col.self_pairs) {
    const int a = col.shapes[j].body, b = col.shapes[k].body;
    EXPECT_NE(a, b);
    EXPECT_FALSE(parent(a) == b || parent(b) == a) << link_of(j) << " " << link_of(k);
    EXPECT_GT(proximity(transformed(world_frame(model, data, a), col.shapes[j].shape),
                        transformed(world_frame(model, data, b), col.shapes[k].shape)).distance, 0)
        << link_of(j) << " " << link_of(k);
    EXPECT_FALSE(link_of(j).starts_with("RLEG") && link_of(k).starts_with("LLEG")) << "excluded by the profile";
  }
  // The pairs the arm-across-the-chest targets need are there.
  auto has = [&](const std::string& x, const std::string& y) {
    return std::any_of(col.self_pairs.begin(), col.self_pairs.end(), [&](const std::array<int, 2>& p) {
      return (link_of(p[0]) == x && link_of(p[1]) == y) || (link_of(p[0]) == y && link_of(p[1]) == x);
    });
  };
  EXPECT_TRUE(has("RARM_LINK5", "CHEST_LINK1"));
  EXPECT_TRUE(has("RARM_LINK3", "CHEST_LINK1"));
  EXPECT_TRUE(has("RARM_LINK5", "LLEG_LINK2"));
  EXPECT_TRUE(has("RARM_LINK5", "LARM_LINK5"));
}

// The published size of HRP-2: about 1.54 m tall, 0.62 m wide (at the shoulders, arms down) and
// 0.36 m deep.
TEST_F(Hrp2Clearance, EnvelopeIsAboutThePublishedSize) {
  const Model& model = robot.model;
  auto envelope = [&](const Eigen::VectorXd& q) {
    const Data data = kinematics(q);
    Eigen::Array3d lo = Eigen::Array3d::Constant(1e9), hi = -lo;
    for (const BodyShape& s : robot.collision.shapes) {
      const Shape w = transformed(world_frame(model, data, s.body), s.shape);
      for (const Vec3& p : {w.a, w.b}) {
        lo = lo.min(p.array() - w.radius);
        hi = hi.max(p.array() + w.radius);
      }
    }
    return Eigen::Array3d(hi - lo);
  };
  const Eigen::Array3d half_sitting = envelope(posture(robot, "half-sitting"));
  EXPECT_NEAR(half_sitting.z(), 1.54, 0.03);
  EXPECT_NEAR(half_sitting.x(), 0.36, 0.04);
  EXPECT_NEAR(envelope(posture(robot, "zero")).y(), 0.62, 0.03);
}

}  // namespace
}  // namespace jointly
