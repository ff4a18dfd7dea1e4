// The agents' gradients (eq. 2 and 3, both objectives) against central finite differences of the
// true distances, the backward-sweep messages against sums over the bodies they stand for, and
// each agent's gradients against a world in which it sees nothing but what it is handed.
#include "support/random_posture.hpp"

#include <jointly/core/agents.hpp>
#include <jointly/robots/robot.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace jointly {
namespace {

class Hrp2Gradients : public ::testing::Test {
 protected:
  Robot robot = load_robot("hrp2");
  Controller controller = stance_controller(robot, posture(robot, "half-sitting"), robot.default_gains);
  std::mt19937 rng{20261213};

  // eps(q) with joint i moved by h, computed from scratch (forward kinematics, no agents).
  template <class Distance>
  double moved(const Eigen::VectorXd& q, int i, double h, Distance distance) {
    Eigen::VectorXd qh = q;
    qh[i] += h;
    Data data = make_data(robot.model);
    set_configuration(robot.model, data, qh);
    forward_kinematics(robot.model, data);
    return distance(data);
  }
};

// |a - b| relative to the size of the gradient; gradients that are zero must be zero in both.
void expect_close(double agent, double finite_difference, const std::string& what) {
  const double scale = std::max(std::abs(finite_difference), 1e-3);
  EXPECT_LT(std::abs(agent - finite_difference) / scale, 1e-6)
      << what << ": agent " << agent << ", finite difference " << finite_difference;
}

TEST_F(Hrp2Gradients, BothObjectivesMatchCentralFiniteDifferencesAt100Postures) {
  const Model& model = robot.model;
  constexpr double h = 1e-6;
  int nonzero_target = 0, nonzero_com = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = testing::random_posture(model, rng);
    const Vec3 target(std::uniform_real_distribution<double>(-0.3, 0.5)(rng),
                      std::uniform_real_distribution<double>(-0.6, 0.4)(rng),
                      std::uniform_real_distribution<double>(0.0, 1.2)(rng));
    CycleState state = make_cycle_state(model, q);
    sense(model, controller, target, state);
    auto eps_target = [&](const Data& d) { return target_distance(model, d, controller.hand, target); };
    auto eps_com = [&](const Data& d) { return com_distance(model, d, controller.support); };
    for (int i = 0; i < model.size(); ++i) {
      const std::string what = model.joints[i].name + " at trial " + std::to_string(trial);
      const double fd_target = (moved(q, i, h, eps_target) - moved(q, i, -h, eps_target)) / (2 * h);
      const double fd_com = (moved(q, i, h, eps_com) - moved(q, i, -h, eps_com)) / (2 * h);
      expect_close(state.agents.grad_target[i], fd_target, "target " + what);
      expect_close(state.agents.grad_com[i], fd_com, "COM " + what);
      nonzero_target += std::abs(fd_target) > 1e-3;
      nonzero_com += std::abs(fd_com) > 1e-3;
    }
  }
  // The comparison must not be vacuous: most agents have a real gradient.
  EXPECT_GT(nonzero_target, 100 * 10);
  EXPECT_GT(nonzero_com, 100 * 15);
}

TEST_F(Hrp2Gradients, TargetGradientIsZeroOffTheHandPath) {
  const Model& model = robot.model;
  CycleState state = make_cycle_state(model, testing::random_posture(model, rng));
  sense(model, controller, Vec3(0.3, -0.2, 0.5), state);
  const std::vector<int> path = model.path_from_root(robot.hand.body);
  for (int i = 0; i < model.size(); ++i)
    if (std::find(path.begin(), path.end(), i) == path.end()) {
      EXPECT_EQ(state.agents.grad_target[i], 0.0) << model.joints[i].name;
    }
}

TEST_F(Hrp2Gradients, ZeroDistanceGivesZeroGradientNotNaN) {
  const Model& model = robot.model;
  const Eigen::VectorXd q = posture(robot, "half-sitting");
  CycleState state = make_cycle_state(model, q);
  const Vec3 hand = world_point(model, state.kinematics, controller.hand);
  sense(model, controller, hand, state);
  EXPECT_TRUE(state.agents.grad_target.allFinite());
  EXPECT_EQ(state.agents.grad_target.norm(), 0.0);
}

TEST_F(Hrp2Gradients, SubtreeMessagesAddUpTheBodiesBeyondEachJoint) {
  const Model& model = robot.model;
  CycleState state = make_cycle_state(model, testing::random_posture(model, rng));
  sense(model, controller, Vec3(0.3, -0.2, 0.5), state);
  const Data& d = state.kinematics;
  for (int i = 0; i < model.size(); ++i) {
    double mass = 0;
    Vec3 moment = Vec3::Zero();
    for (int k = i; k < model.joints[i].subtree_end; ++k) {
      mass += model.bodies[k].mass;
      moment += model.bodies[k].mass * d.world_from_body[k].act(model.bodies[k].com);
    }
    const Subtree& s = state.agents.subtree[i];
    EXPECT_NEAR(s.mass, mass, 1e-12) << model.joints[i].name;
    EXPECT_LT((s.first_moment - moment).norm(), 1e-12) << model.joints[i].name;
    // The hand point reaches exactly the agents on the hand's path.
    const int hand = controller.hand.body;
    EXPECT_EQ(s.has_hand, hand >= i && hand < model.joints[i].subtree_end) << model.joints[i].name;
    if (s.has_hand) {
      EXPECT_LT((s.hand - world_point(model, d, controller.hand)).norm(), 1e-15);
    }
  }
  EXPECT_NEAR(state.agents.shared.total_mass, model.total_mass(), 1e-12);
  EXPECT_LT((state.agents.shared.com - center_of_mass(model, d)).norm(), 1e-12);
}

// Locality: agent i's gradients are the same when every other body's frame, every other agent's
// subtree message and every joint angle are NaN. It reads only its own world frame (handed down
// by its parent and its own transform), its own subtree's message and the shared state.
TEST_F(Hrp2Gradients, EachAgentReadsOnlyItsOwnFrameItsOwnMessageAndTheSharedState) {
  const Model& model = robot.model;
  CycleState state = make_cycle_state(model, testing::random_posture(model, rng));
  sense(model, controller, Vec3(0.3, -0.2, 0.5), state);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Frame unknown{Mat3::Constant(nan), Vec3::Constant(nan)};
  const Subtree unheard{true, Vec3::Constant(nan), nan, Vec3::Constant(nan)};
  for (int i = 0; i < model.size(); ++i) {
    Data blind = state.kinematics;
    AgentData agents = state.agents;
    blind.q.setConstant(nan);
    blind.cos_q.setConstant(nan);
    blind.sin_q.setConstant(nan);
    for (int k = 0; k < model.size(); ++k) {
      if (k == i) continue;
      blind.world_from_body[k] = unknown;
      agents.subtree[k] = unheard;
    }
    agent_gradients(model, blind, agents);
    const std::string& name = model.joints[i].name;
    EXPECT_EQ(agents.grad_target[i], state.agents.grad_target[i]) << name;
    EXPECT_EQ(agents.grad_com[i], state.agents.grad_com[i]) << name;
    EXPECT_EQ(agents.hand_derivative[i], state.agents.hand_derivative[i]) << name;
    EXPECT_EQ(agents.moment_derivatives[i], state.agents.moment_derivatives[i]) << name;
  }
}

}  // namespace
}  // namespace jointly
