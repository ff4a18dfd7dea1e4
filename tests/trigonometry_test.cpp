// The joints' cached cosines and sines (model.hpp): updated incrementally by move_joint and
// turn_joint, computed again from q every kIncrementalMoves updates, they stay within 1e-12 of the
// library's cos(q) and sin(q).
#include <jointly/core/controller.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace jointly {
namespace {

double cache_error(const Data& d, int i) {
  return std::max(std::abs(d.cos_q[i] - std::cos(d.q[i])), std::abs(d.sin_q[i] - std::sin(d.q[i])));
}

// One joint moved a million times by steps up to the speed limit over a period (the cycle's
// moves), and turned to random angles: its cache never drifts more than 1e-12 from the library.
TEST(IncrementalTrigonometry, OneJointOverAMillionMoves) {
  const Model& model = testing::hrp2().robot.model;
  Data d = make_data(model);
  set_configuration(model, d, testing::hrp2().q0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.015, 0.0151), angle(-3, 3);
  double worst = 0;
  for (int k = 0; k < 1000000; ++k) {
    if (k % 1000 == 999) {
      const double a = angle(rng);
      turn_joint(d, 0, std::cos(a), std::sin(a));
    } else {
      move_joint(model, d, 0, step(rng));
    }
    worst = std::max(worst, cache_error(d, 0));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(worst, 0.0);  // the cache is updated, not computed: it does differ
}

// HRP-2's whole controller, 3000 cycles between two targets (so that the joints keep moving):
// every joint's cache after every cycle.
TEST(IncrementalTrigonometry, EveryJointOver3000Cycles) {
  const testing::Hrp2Stance& h = testing::hrp2();
  const Model& model = h.robot.model;
  const Controller c = stance_controller(h.robot, h.q0, h.robot.default_gains);
  CycleState state = make_cycle_state(model, h.q0);
  const Vec3 targets[] = {Vec3(0.25, -0.15, 0.05), Vec3(0.3, -0.3, 0.8)};
  double worst = 0, travelled = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::VectorXd before = state.kinematics.q;
    control_cycle(model, c, targets[(k / 300) % 2], state);
    travelled += (state.kinematics.q - before).lpNorm<1>();
    for (int i = 0; i < model.size(); ++i) worst = std::max(worst, cache_error(state.kinematics, i));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(travelled, 10.0);
}

// turn_joint moves q by the angle between the cached pair and the new one, whatever its size.
TEST(IncrementalTrigonometry, TurnJointTakesTheNearestAngle) {
  const Model& model = testing::hrp2().robot.model;
  Data d = make_data(model);
  set_configuration(model, d, Eigen::VectorXd::Constant(model.size(), 3.0));
  turn_joint(d, 1, std::cos(-3.0), std::sin(-3.0));  // across +-pi: 3 -> 2 pi - 3, not -3
  EXPECT_NEAR(d.q[1], 2 * std::numbers::pi - 3.0, 1e-15);
  turn_joint(d, 1, std::cos(0.5), std::sin(0.5));
  EXPECT_NEAR(d.q[1], 0.5, 1e-14);  // -2.78 rad of turn, the short way, not +3.5
}

}  // namespace
}  // namespace jointly
