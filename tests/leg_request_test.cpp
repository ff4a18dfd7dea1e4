// What a held leg asks of its hip carriers to keep off its own limits and its knee off the
// stretch (hold.hpp, ask_carriers): the gradient step -kLegLimitRequest R^T dphi/dq_leg. Checked
// against a central finite difference of phi along the request, with the leg closed again after
// each displacement: d phi / dt = dphi/dq_leg^T R request = -|request|^2 / kLegLimitRequest. And it
// is local: only free carriers of the hip are asked, never a locked one. The knee's band keeps a
// low target beside the other foot from stretching the held knee, where it turned with the
// agents' smallest back and forth.
#include <jointly/core/controller.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <jointly/fitness/metrics.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace jointly {
namespace {

// phi of the free joints of the held leg. HRP-2's knee (the leg's fourth joint) is stretched at 0
// and bends to positive angles (ClosedFormLeg.Hrp2sHeldKneeIsStretchedAtZeroAndBendsForward).
double limit_potential(const Model& model, const Eigen::VectorXd& q, const HoldModel& hold, const std::vector<char>& locked) {
  double phi = 0;
  for (int j : hold.leg) {
    if (locked[j]) continue;
    const JointModel& joint = model.joints[j];
    const double inside = std::max(0.0, kLegLimitBand - std::min(q[j] - joint.lower, joint.upper - q[j]));
    phi += 0.5 * inside * inside;
  }
  const int knee = hold.leg[3];
  const double stretched = locked[knee] ? 0.0 : std::max(0.0, kKneeStretchBand - q[knee]);
  return phi + 0.5 * stretched * stretched;
}

// The held knee's smallest angle over an episode.
double least_knee_angle(const Episode& e, const HoldModel& hold) {
  double least = 1e9;
  for (const CycleRecord& r : e.trace) least = std::min(least, r.q[hold.leg[3]]);
  return least;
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

// Postures of episodes whose left hip comes near its limits (a low target with the right
// shoulder's pitch locked; with no other lock, and with a carrier locked) or whose left knee comes
// within its band (a low target beside the right foot with the chest's yaw locked), checked every
// 20 cycles.
TEST(LegRequest, IsTheGradientStepOfTheLegsLimitPotentialThroughItsAnswer) {
  const Model& model = testing::hrp2().robot.model;
  int asked = 0, knee_asked = 0;
  const std::vector<std::pair<Vec3, std::vector<std::string>>> cases = {
      {{0.223, -0.09, 0.258}, {"RARM_JOINT0"}},
      {{0.223, -0.09, 0.258}, {"RARM_JOINT0", "RLEG_JOINT0"}},
      {{0.25, -0.45, 0.1}, {"CHEST_JOINT0"}}};
  for (const auto& [target, failed] : cases) {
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
      knee_asked += q[hold.leg[3]] < kKneeStretchBand;
      const double h = 1e-5 / request.lpNorm<Eigen::Infinity>();
      const double slope = (potential_after(c, q, request, h) - potential_after(c, q, request, -h)) / (2 * h);
      const double expected = -request.squaredNorm() / kLegLimitRequest;
      EXPECT_NEAR(slope, expected, 1e-4 * std::abs(expected)) << "cycle " << k << " with " << failed.size() << " locked";
    }
  }
  // Not vacuous: the left hip spends part of the first two episodes within the band, the knee
  // part of the third.
  EXPECT_GE(asked, 10);
  EXPECT_GE(knee_asked, 3);
}

// Low targets beside the right foot, with the chest's yaw locked (and the right shoulder's
// pitch): the default gains straightened the held knee to 0.054-0.060 rad before it had a band, and
// keep it at 0.277-0.283 now.
TEST(LegRequest, TheDefaultGainsKeepTheHeldKneeOffItsStretch) {
  const Controller c = stance_controller(testing::hrp2().robot, testing::hrp2().q0, testing::hrp2().robot.default_gains);
  const HoldModel& hold = c.holds.feet.front();
  const std::vector<std::pair<Vec3, std::vector<std::string>>> cases = {
      {{0.25, -0.45, 0.1}, {"CHEST_JOINT0"}},
      {{0.3, -0.5, 0.1}, {"CHEST_JOINT0"}},
      {{0.25, -0.5, 0.2}, {"CHEST_JOINT0", "RARM_JOINT0"}}};
  for (const auto& [target, failed] : cases) {
    const Episode e = testing::hrp2().reach(target, failed);
    EXPECT_EQ(e.outcome, Outcome::reached);
    EXPECT_GT(least_knee_angle(e, hold), kKneeStretchBand - 0.05) << target.transpose();
  }
}

// The energy preset's champion of seed 1 (tests/data), on its held-out low target with the chest's
// yaw failed, as `reach` runs it (bodies kept apart): the held knee went down to 0.058 rad, and it
// and the ankle's pitch turned 30 and 26 times a second (chatter 2.21, worst joint 30.4). Now
// within both of issue 6's bounds: 0.20 and 1.25.
TEST(LegRequest, AChampionsHeldKneeAndAnkleNoLongerTurnAtItsStretch) {
  Robot robot = load_robot("hrp2");
  robot.self_collision = true;
  const Gains gains = read_gains(robot, std::string(JOINTLY_TEST_DATA) + "/energy_champion_seed1.json");
  const Eigen::VectorXd q0 = posture(robot, robot.start_posture);
  const Controller c = stance_controller(robot, q0, gains, joint_indices(robot, {"CHEST_JOINT0"}, "test"));
  EpisodeOptions options;
  options.max_cycles = 2000;
  options.record = true;
  const Task task = point_task(Vec3(0.2, -0.3, 0.1));
  MetricsRecorder recorder(robot.model, c.period, task);
  const Episode e = run_episode(robot.model, c, q0, task, options, [&recorder](const CycleState& s) { recorder.observe(s); });
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_GT(least_knee_angle(e, c.holds.feet.front()), kKneeStretchBand - 0.05);
  EXPECT_LE(recorder.metrics().chatter, 0.5);
  EXPECT_LE(recorder.metrics().chatter_worst_joint, 3.0);
}

}  // namespace
}  // namespace jointly
