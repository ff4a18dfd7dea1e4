// What a held leg asks of its hip carriers to keep off its own limits (hold.hpp, ask_carriers):
// the gradient step -kLegLimitRequest R^T dphi/dq_leg. Checked against a central finite
// difference of phi along the request, with the leg closed again after each displacement:
// d phi / dt = dphi/dq_leg^T R request = -|request|^2 / kLegLimitRequest. And it is local: only
// free carriers of the hip are asked, never a locked one.
#include <jointly/core/controller.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace jointly {
namespace {

// phi of the free joints of the held leg.
double limit_potential(const Model& model, const Eigen::VectorXd& q, const HoldModel& hold, const std::vector<char>& locked) {
  double phi = 0;
  for (int j : hold.leg) {
    if (locked[j]) continue;
    const JointModel& joint = model.joints[j];
    const double inside = std::max(0.0, kLegLimitBand - std::min(q[j] - joint.lower, joint.upper - q[j]));
    phi += 0.5 * inside * inside;
  }
  return phi;
}

// phi after the carriers moved by t * request and the leg closed the foot again.
double potential_after(const Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& request, double t) {
  const Model& model = testing::hrp2().robot.model;
  const HoldModel& hold = c.holds.feet.front();
  CycleState s = make_cycle_state(model, q + t * request);
  const HoldResult r = restore_hold(model, s.kinematics, hold, hold_error(model, s.kinematics, hold), c.locked, q, c.period);
  EXPECT_TRUE(r.converged);
  return limit_potential(model, s.kinematics.q, hold, c.locked);
}

// Postures of an episode whose left hip comes near its limits (a low target with the right
// shoulder's pitch locked), checked every 20 cycles; with no lock, and with a carrier locked.
TEST(LegRequest, IsTheGradientStepOfTheLegsLimitPotentialThroughItsAnswer) {
  const Model& model = testing::hrp2().robot.model;
  const Vec3 target(0.223, -0.09, 0.258);
  int asked = 0;
  for (const std::vector<std::string>& failed : {std::vector<std::string>{"RARM_JOINT0"},
                                                 std::vector<std::string>{"RARM_JOINT0", "RLEG_JOINT0"}}) {
    const std::vector<int> locked_joints = joint_indices(testing::hrp2().robot, failed, "test");
    const Controller c = stance_controller(testing::hrp2().robot, testing::hrp2().q0, testing::hrp2().robot.default_gains, locked_joints);
    const HoldModel& hold = c.holds.feet.front();
    const Episode e = testing::hrp2().reach(target, locked_joints);
    for (std::size_t k = 0; k < e.trace.size(); k += 20) {
      const Eigen::VectorXd& q = e.trace[k].q;
      CycleState s = make_cycle_state(model, q);
      sense(model, c, target, s);
      const Eigen::VectorXd& request = s.holds.carrier_request;
      for (int i = 0; i < model.size(); ++i) {
        if (!c.holds.carries_hips[i] || c.locked[i]) {
          ASSERT_EQ(request[i], 0.0) << model.joints[i].name;
        }
      }
      if (limit_potential(model, q, hold, c.locked) == 0) {
        EXPECT_TRUE(request.isZero(0)) << "cycle " << k;
        continue;
      }
      ++asked;
      const double h = 1e-5 / request.lpNorm<Eigen::Infinity>();
      const double slope = (potential_after(c, q, request, h) - potential_after(c, q, request, -h)) / (2 * h);
      const double expected = -request.squaredNorm() / kLegLimitRequest;
      EXPECT_NEAR(slope, expected, 1e-4 * std::abs(expected)) << "cycle " << k << " with " << failed.size() << " locked";
    }
  }
  // Not vacuous: the left hip spends part of both episodes within the band.
  EXPECT_GE(asked, 10);
}

}  // namespace
}  // namespace jointly
