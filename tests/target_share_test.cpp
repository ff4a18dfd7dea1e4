// The target's share of an agent's step (controller.cpp, target_share): min(1, D1 / (z D2)) in
// place of eq. 4's D1 / (D1 + D2), z the shared balance zone (1 until the hand stalls). Checked on
// every agent, with the support polygon of the stance but no held foot (the hold reshapes the
// hips' step: hold_test's business), against eq. 4 written out here from the sensed gradients and
// the support geometry of the COM, with the clearance objective taking its part lambda of the
// target's share, or of lambda where that is larger, where HRP-2's bodies come near each other
// (clearance.hpp), and within every joint's speed limit times the cycle's speed share. The joints
// may speed up at once here: every trial is a first step from rest, which the acceleration limit
// (acceleration_test.cpp) would hold to a_max T^2.
#include "support/no_acceleration_limit.hpp"
#include "support/random_posture.hpp"

#include <jointly/core/controller.hpp>
#include <jointly/robots/robot.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace jointly {
namespace {

TEST(TargetShare, StepsBlendTheObjectivesByMinOfOneAndD1OverZoneTimesD2) {
  const Robot robot = testing::hrp2_without_acceleration_limit();
  const Model& model = robot.model;
  Controller controller = stance_controller(robot, posture(robot, "half-sitting"), robot.default_gains);
  controller.holds = make_holds(model, {});
  std::mt19937 rng{20261214};
  std::mt19937 zone_rng{20261215};  // apart, so that the postures and obstacles stay as they were
  int blended = 0, target_only = 0, keeping_clear = 0, clear_before_balance = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Postures between half-sitting and a random one: the COM anywhere from the centre to outside.
    const double w = std::uniform_real_distribution<double>(0.0, 0.6)(rng);
    const Eigen::VectorXd q = (1 - w) * posture(robot, "half-sitting") + w * testing::random_posture(model, rng);
    CycleState state = make_cycle_state(model, q);
    // Every other trial, an obstacle 2 to 4 cm from the hand's shape: lambda > 0.
    if (trial % 2) state.clearance.obstacles = {sphere(world_point(model, state.kinematics, controller.hand) + Vec3(0, 0, 0.1), 0.035)};
    sense(model, controller, Vec3(0.4, -0.3, 0.6), state);
    // Half the trials with the zone of a stalled hand (a first cycle's approach speed is
    // infinite, so step() narrows it no further).
    const double zone = trial % 4 < 2 ? 1.0 : std::uniform_real_distribution<double>(kNarrowestBalanceZone, 1.0)(zone_rng);
    state.agents.shared.balance_zone = zone;
    const SupportGeometry g = support_geometry(controller.support, state.agents.shared.com.head<2>());
    const double share = g.edge_distance <= 0 ? 0.0 : std::min(1.0, g.edge_distance / (zone * g.centre_distance));
    const AgentData before = state.agents;
    // The cycle's speed share (controller.hpp), from every free agent's reach of the COM.
    double com_reach = 0;
    for (int i = 0; i < model.size(); ++i)
      com_reach += before.moment_derivatives[i].head<2>().lpNorm<1>() / before.shared.total_mass * model.joints[i].max_speed * controller.period;
    const double speed_share = std::min(1.0, std::max(0.0, g.edge_distance) / com_reach);
    const ClearanceData clearance = state.clearance;
    const double lambda = clearance.priority;
    step(model, controller, state);
    for (int i = 0; i < model.size(); ++i) {
      const JointModel& joint = model.joints[i];
      const double wanted = -share * (1 - lambda) * controller.gains.alpha_target[i] * before.grad_target[i] -
                            (1 - share) * controller.gains.alpha_com[i] * before.grad_com[i] -
                            std::max(share, lambda) * lambda * controller.clearance.gain * clearance.gradient[i];
      const double reach = speed_share * joint.max_speed * controller.period;
      const double expected = std::clamp(q[i] + std::clamp(wanted, -reach, reach), joint.lower, joint.upper) - q[i];
      EXPECT_NEAR(state.agents.step[i], expected, 1e-12) << model.joints[i].name << " at trial " << trial;
    }
    blended += share > 0 && share < 1;
    target_only += share == 1;
    keeping_clear += lambda > 0 && share > 0;
    clear_before_balance += lambda > share;
  }
  EXPECT_GT(keeping_clear, 50);
  EXPECT_GT(clear_before_balance, 10);
  // Both regimes must occur, or the check says nothing about one of them.
  EXPECT_GT(blended, 10);
  EXPECT_GT(target_only, 10);
}

}  // namespace
}  // namespace jointly
