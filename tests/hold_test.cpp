// The held foot with failed agents: a locked joint never moves, whether it carries the hip of the
// held leg, belongs to that leg or is anywhere else; and a leg with a locked joint still holds its
// foot while the hand reaches targets that a posture with that joint at its start value reaches.
#include <jointly/core/episode.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <random>

namespace jointly {
namespace {

constexpr double kPeriod = 0.005;

using testing::hrp2;
using testing::Hrp2Stance;

std::string names(const std::vector<int>& joints) {
  std::string s;
  for (int j : joints) s += hrp2().robot.model.joints[j].name + " ";
  return s;
}

// Every recorded cycle: every locked joint where it started (to 1e-12 rad), every joint inside its
// limits and within its speed limit of the previous cycle, the COM projection inside the support
// polygon; the held foot within 1 mm and 0.01 rad over the episode.
void expect_locked_and_valid(const Episode& e, const std::vector<int>& failed) {
  const Model& model = hrp2().robot.model;
  ASSERT_FALSE(e.trace.empty());
  for (std::size_t c = 0; c < e.trace.size(); ++c) {
    const CycleRecord& r = e.trace[c];
    ASSERT_GT(r.support_margin, 0.0) << "COM projection outside the support polygon at cycle " << c;
    for (int j : failed)
      ASSERT_LE(std::abs(r.q[j] - hrp2().q0[j]), 1e-12) << model.joints[j].name << " is locked and moved at cycle " << c;
    for (int i = 0; i < model.size(); ++i) {
      const JointModel& j = model.joints[i];
      ASSERT_GE(r.q[i], j.lower) << j.name << " at cycle " << c;
      ASSERT_LE(r.q[i], j.upper) << j.name << " at cycle " << c;
      if (c > 0) {
        ASSERT_LE(std::abs(r.q[i] - e.trace[c - 1].q[i]), j.max_speed * kPeriod * (1 + 1e-9)) << j.name;
      }
    }
  }
  EXPECT_LT(e.max_foot_slip, 1e-3);
  EXPECT_LT(e.max_foot_tilt, 0.01);
}

// Random failure sets of one to four agents, each with at least one leg joint: a carrier of the
// held leg's hip (HRP-2 is rooted at the right sole, so the right leg carries the left hip) or a
// joint of the held left leg; the others from the chest and the right arm.
TEST(HoldFailures, LockedJointsNeverMoveWhateverTheyCarry) {
  // The paper's support leg, which pulls from the start: the legs move and veto in most trials.
  const Model& model = hrp2().robot.model;
  std::vector<int> legs, others;
  for (int i = 0; i < model.size(); ++i) {
    const std::string& name = model.joints[i].name;
    if (name.starts_with("RLEG") || name.starts_with("LLEG")) legs.push_back(i);
    if (name.starts_with("CHEST") || name.starts_with("RARM")) others.push_back(i);
  }
  ASSERT_EQ(legs.size(), 12u);
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> x(0.15, 0.45), y(-0.45, 0.05), z(0.05, 1.0);
  int leg_locks_that_moved_the_legs = 0, vetoed = 0;
  for (int trial = 0; trial < 24; ++trial) {
    std::vector<int> failed = {legs[std::uniform_int_distribution<std::size_t>(0, legs.size() - 1)(rng)]};
    const int extra = std::uniform_int_distribution<int>(0, 3)(rng);
    std::vector<int> pool = legs;
    pool.insert(pool.end(), others.begin(), others.end());
    std::shuffle(pool.begin(), pool.end(), rng);
    for (int j : pool)
      if (static_cast<int>(failed.size()) <= extra && std::find(failed.begin(), failed.end(), j) == failed.end())
        failed.push_back(j);
    const Vec3 target(x(rng), y(rng), z(rng));
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + names(failed));
    const Episode e = testing::hrp2_paper_leg().reach(target, failed);
    expect_locked_and_valid(e, failed);
    // Not vacuous: the other leg joints did move, and the leg did veto.
    double leg_motion = 0;
    for (int j : legs) leg_motion = std::max(leg_motion, std::abs(e.trace.back().q[j] - hrp2().q0[j]));
    leg_locks_that_moved_the_legs += leg_motion > 0.01;
    vetoed += e.vetoed_cycles > 0;
  }
  EXPECT_GE(leg_locks_that_moved_the_legs, 12);
  EXPECT_GE(vetoed, 12);
}

// The error of the left sole against where it stands at q0, computed from scratch: position, and
// the rotation vector of the error rotation (Eigen's angle-axis, not the hold's formula).
Eigen::Matrix<double, 6, 1> left_sole_error(const Eigen::VectorXd& q) {
  const Robot& robot = hrp2().robot;
  auto sole = [&](const Eigen::VectorXd& at) {
    Data d = make_data(robot.model);
    set_configuration(robot.model, d, at);
    forward_kinematics(robot.model, d);
    return sole_frame(robot, d, robot.soles[1]);
  };
  const Frame held = sole(hrp2().q0), now = sole(q);
  const Eigen::AngleAxisd turn(Mat3(held.rotation * now.rotation.transpose()));
  Eigen::Matrix<double, 6, 1> e;
  e << held.translation - now.translation, turn.angle() * turn.axis();
  return e;
}

using JointMoves = std::vector<std::pair<std::string, double>>;

// A posture with `locked` at its start value and both feet where they stand: the right leg and
// the arm moved by `moves`, then a Gauss-Newton iteration (finite-difference Jacobian of the FK)
// over the right leg and the left leg's free joints puts the left sole back.
Eigen::VectorXd closed_posture(int locked, const JointMoves& moves) {
  const Hrp2Stance& h = hrp2();
  Eigen::VectorXd q = h.q0;
  for (const auto& [name, dq] : moves) q[h.joint(name)] += dq;
  std::vector<int> unknowns;
  for (const char* side : {"RLEG_JOINT", "LLEG_JOINT"})
    for (int k = 0; k < 6; ++k)
      if (h.joint(side + std::to_string(k)) != locked) unknowns.push_back(h.joint(side + std::to_string(k)));
  for (int iteration = 0; iteration < 100 && left_sole_error(q).norm() > 1e-13; ++iteration) {
    Eigen::MatrixXd jac(6, unknowns.size());
    for (std::size_t c = 0; c < unknowns.size(); ++c) {
      Eigen::VectorXd plus = q, minus = q;
      plus[unknowns[c]] += 1e-7;
      minus[unknowns[c]] -= 1e-7;
      jac.col(c) = (left_sole_error(minus) - left_sole_error(plus)) / 2e-7;  // d(sole motion)/dq
    }
    const Eigen::VectorXd dq = jac.transpose() * (jac * jac.transpose()).lu().solve(left_sole_error(q));
    for (std::size_t c = 0; c < unknowns.size(); ++c) q[unknowns[c]] += dq[c];
  }
  return q;
}

// Postures to build for each locked left-leg joint: the arm and chest alone (the legs stand), then
// the right leg bending and leaning with the arm (the left leg follows with its free joints).
const std::vector<JointMoves>& reachable_postures() {
  static const std::vector<JointMoves> postures = {
      {{"CHEST_JOINT0", 0.3}, {"RARM_JOINT0", -0.5}, {"RARM_JOINT3", -0.6}},
      {{"RLEG_JOINT2", -0.25}, {"RLEG_JOINT3", 0.5}, {"RLEG_JOINT4", -0.25}, {"RARM_JOINT0", -0.8},
        {"RARM_JOINT1", -0.2}, {"CHEST_JOINT1", 0.3}},
      {{"RLEG_JOINT1", 0.06}, {"RLEG_JOINT5", -0.06}, {"RLEG_JOINT2", -0.1}, {"RLEG_JOINT0", 0.1},
        {"RARM_JOINT0", -0.3}, {"RARM_JOINT2", 0.4}},
  };
  return postures;
}

class LeftLegFailure : public ::testing::TestWithParam<int> {};

TEST_P(LeftLegFailure, FootHeldAndReachableTargetsReached) {
  const Hrp2Stance& h = hrp2();
  const Model& model = h.robot.model;
  const int locked = h.joint("LLEG_JOINT" + std::to_string(GetParam()));
  const Controller c = stance_controller(h.robot, h.q0, h.robot.default_gains, {locked});
  int leg_targets = 0;
  for (std::size_t p = 0; p < reachable_postures().size(); ++p) {
    SCOPED_TRACE(model.joints[locked].name + " locked, posture " + std::to_string(p));
    // The target is the hand of a posture verified here with the FK: locked joint at its start,
    // left sole in place, inside the limits, COM over the support polygon.
    const Eigen::VectorXd q = closed_posture(locked, reachable_postures()[p]);
    ASSERT_EQ(q[locked], h.q0[locked]);
    ASSERT_LT(left_sole_error(q).head<3>().norm(), 1e-9);
    ASSERT_LT(left_sole_error(q).tail<3>().norm(), 1e-9);
    Data d = make_data(model);
    set_configuration(model, d, q);
    forward_kinematics(model, d);
    for (int i = 0; i < model.size(); ++i) {
      ASSERT_GE(q[i], model.joints[i].lower) << model.joints[i].name;
      ASSERT_LE(q[i], model.joints[i].upper) << model.joints[i].name;
    }
    ASSERT_GT(support_geometry(c.support, center_of_mass(model, d).head<2>()).edge_distance, 0.01);
    const Vec3 target = world_point(model, d, h.robot.hand);
    Data start = make_data(model);
    set_configuration(model, start, h.q0);
    forward_kinematics(model, start);
    ASSERT_GT((target - world_point(model, start, h.robot.hand)).norm(), 0.05);
    double leg_change = 0;
    for (int k = 0; k < 6; ++k) {
      const int j = h.joint("RLEG_JOINT" + std::to_string(k));
      leg_change = std::max(leg_change, std::abs(q[j] - h.q0[j]));
    }
    leg_targets += leg_change > 0.05;

    const Episode e = h.reach(target, std::vector<int>{locked});
    EXPECT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " at " << e.final_distance << " m";
    expect_locked_and_valid(e, {locked});
  }
  EXPECT_GE(leg_targets, 2);  // most postures move the legs, not only the arm
}

INSTANTIATE_TEST_SUITE_P(Hrp2, LeftLegFailure, ::testing::Range(0, 6),
                         [](const ::testing::TestParamInfo<int>& info) { return "LLEG_JOINT" + std::to_string(info.param); });

}  // namespace
}  // namespace jointly
