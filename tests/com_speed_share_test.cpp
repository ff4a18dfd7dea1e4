// The cycle's speed share (controller.hpp, AgentData::speed_share): near the support edge every
// agent's speed limit shrinks to D1 over what all the free agents at their limits could carry the
// COM's floor projection in one cycle. Checked with every agent asking far more than its limit (the
// gains multiplied by 1e4), from postures between half-sitting and random ones, with no held foot
// (so that the step is the agents' alone) and no acceleration limit (every trial is a first step
// from rest, which it would hold to a_max T^2): the COM that forward kinematics gives after the step
// (center_of_mass, not the agents' messages) has moved by no more than D1 plus a second-order
// rest, and stays inside the support polygon; every agent's step stays within its shrunk limit.
#include "support/no_acceleration_limit.hpp"
#include "support/random_posture.hpp"

#include <jointly/core/controller.hpp>
#include <jointly/robots/robot.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

TEST(ComSpeedShare, NoStepOfAllTheAgentsCarriesTheComOverTheEdge) {
  const Robot robot = testing::hrp2_without_acceleration_limit();
  const Model& model = robot.model;
  Gains eager = robot.default_gains;
  eager.alpha_target *= 1e4;
  eager.alpha_com *= 1e4;
  Controller controller = stance_controller(robot, posture(robot, "half-sitting"), eager);
  controller.holds = make_holds(model, {});
  const Vec3 target(0.4, -0.3, 0.3);
  std::mt19937 rng{20261219};
  int near_edge = 0, would_have_crossed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double w = std::uniform_real_distribution<double>(0.0, 0.5)(rng);
    const Eigen::VectorXd q = (1 - w) * posture(robot, "half-sitting") + w * testing::random_posture(model, rng);
    CycleState state = make_cycle_state(model, q);
    sense(model, controller, target, state);
    const double room = state.agents.shared.support.edge_distance;
    if (room <= 0) continue;  // already outside: nothing to keep
    const Vec2 com_before = center_of_mass(model, state.kinematics).head<2>();
    step(model, controller, state);
    const double share = state.agents.speed_share;
    const Vec2 moved = center_of_mass(model, state.kinematics).head<2>() - com_before;
    double full_speed_motion = 0;  // the same steps without the share, to first order
    for (int i = 0; i < model.size(); ++i) {
      const double reach = model.joints[i].max_speed * controller.period;
      ASSERT_LE(std::abs(state.agents.step[i]), share * reach + 1e-15) << model.joints[i].name << ", trial " << trial;
      if (share < 1) full_speed_motion += std::abs(state.agents.step[i]) / share *
                                          state.agents.moment_derivatives[i].head<2>().norm() / state.agents.shared.total_mass;
    }
    // The share bounds the first order; the rest is of the order of the steps (under 0.02 rad)
    // times the first.
    EXPECT_LE(moved.norm(), 1.02 * room) << "trial " << trial << ", D1 " << room;
    near_edge += share < 1;
    would_have_crossed += full_speed_motion > room;
    sense(model, controller, target, state);  // D1 after the step
    EXPECT_GT(state.agents.shared.support.edge_distance, 0.0) << "trial " << trial << ", D1 before " << room;
  }
  // Not vacuous: the share acted (67 of 246 trials inside), and mostly where the agents' full
  // steps would have carried the COM further than the edge (64).
  EXPECT_GT(near_edge, 50);
  EXPECT_GT(would_have_crossed, 50);
}

}  // namespace
}  // namespace jointly
