// What a held leg asks of its hip carriers to keep off its own limits and its knee off the
// stretch (hold.hpp, ask_carriers): the gradient step -kLegLimitRequest R^T dphi/dq_leg, cut where
// it would carry the leg more than kLegRequestShare of the way to phi's minimum along it. Checked
// against central finite differences with the leg closed again after each displacement: phi's
// gradient over the hip carriers, and the leg's motion along the request. And it is local: only
// free carriers of the hip are asked, never a locked one. The knee's band and the veto's approach
// reach keep a low target beside the other foot from stretching the held knee, where it turned
// with the agents' smallest back and forth, and the approach reach keeps the leg's joints off
// their limits, where the exact closure failed.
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

// A joint's smallest angle over an episode.
double least_angle(const Episode& e, int joint) {
  double least = 1e9;
  for (const CycleRecord& r : e.trace) least = std::min(least, r.q[joint]);
  return least;
}

// What the exact closure may add to the veto's first-order approach (hold.cpp, kApproachSlack).
constexpr double kApproachSlackInTest = 1e-5;

// How a joint of the held leg came nearer a bound over an episode, against its approach reach
// (kApproachRate of its distance beyond `nearest` a cycle): by how much it went past the reach at
// most (rad; at most 0 where the veto held it), and the largest share of the reach taken. `side`
// is +1 for a bound below the joint (a lower limit, the knee's stretch), -1 for one above.
struct Approach {
  double beyond_reach = -1e9;
  double largest_share = 0;
};

Approach approach(const Episode& e, int joint, double bound, double side, double nearest) {
  Approach a;
  for (std::size_t k = 1; k < e.trace.size(); ++k) {
    const double before = e.trace[k - 1].q[joint], closer = side * (before - e.trace[k].q[joint]);
    const double reach = kApproachRate * std::max(0.0, side * (before - bound) - nearest);
    a.beyond_reach = std::max(a.beyond_reach, closer - reach);
    if (reach > 0) a.largest_share = std::max(a.largest_share, closer / reach);
  }
  return a;
}

Approach knee_approach(const Episode& e, const HoldModel& hold) { return approach(e, hold.leg[3], 0.0, 1, kKneeNearest); }

// The largest excess over its approach reach of any held leg joint towards either of its limits.
double beyond_limit_reach(const Model& model, const Episode& e, const HoldModel& hold) {
  double beyond = -1e9;
  for (int j : hold.leg) {
    beyond = std::max(beyond, approach(e, j, model.joints[j].lower, 1, kLimitNearest).beyond_reach);
    beyond = std::max(beyond, approach(e, j, model.joints[j].upper, -1, kLimitNearest).beyond_reach);
  }
  return beyond;
}

// How far each free joint of the held leg is into its bands, towards their inside: -dphi/dq_leg.
Eigen::VectorXd into_bands(const Model& model, const Eigen::VectorXd& q, const HoldModel& hold, const std::vector<char>& locked) {
  Eigen::VectorXd off = Eigen::VectorXd::Zero(model.size());
  for (int j : hold.leg) {
    if (locked[j]) continue;
    const JointModel& joint = model.joints[j];
    off[j] = std::max(0.0, kLegLimitBand - (q[j] - joint.lower)) - std::max(0.0, kLegLimitBand - (joint.upper - q[j]));
  }
  const int knee = hold.leg[3];
  if (!locked[knee]) off[knee] += std::max(0.0, kKneeStretchBand - q[knee]);
  return off;
}

// The configuration after the carriers moved by `displacement` from q and the leg closed the foot
// again.
Eigen::VectorXd closed_after(const Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& displacement) {
  const Model& model = testing::hrp2().robot.model;
  const HoldModel& hold = c.holds.feet.front();
  CycleState s = make_cycle_state(model, q + displacement);
  const HoldResult r = restore_hold(model, s.kinematics, hold, hold_error(model, s.kinematics, hold), c.locked, q, 1.0);
  EXPECT_TRUE(r.converged);
  return s.kinematics.q;
}

// Postures of episodes whose left hip comes near its limits (a low target with the right
// shoulder's pitch locked; with no other lock, and with a carrier locked) or whose left knee comes
// within its band (a low target beside the right foot with the chest's yaw locked), checked every
// 20 cycles.
TEST(LegRequest, IsTheGradientStepOfTheLegsLimitPotentialThroughItsAnswer) {
  const Model& model = testing::hrp2().robot.model;
  int asked = 0, knee_asked = 0, cut_requests = 0;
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
      // phi's gradient over the free carriers, and the leg's motion along the request.
      const double h = 1e-6;
      Eigen::VectorXd gradient = Eigen::VectorXd::Zero(model.size());
      for (int j : hold.hips) {
        if (c.locked[j]) continue;
        const Eigen::VectorXd e = h * Eigen::VectorXd::Unit(model.size(), j);
        gradient[j] = (limit_potential(model, closed_after(c, q, e), hold, c.locked) -
                       limit_potential(model, closed_after(c, q, -e), hold, c.locked)) / (2 * h);
      }
      const double t = 1e-5 / request.lpNorm<Eigen::Infinity>();
      Eigen::VectorXd moved = (closed_after(c, q, t * request) - closed_after(c, q, -t * request)) / (2 * t);
      for (int j = 0; j < model.size(); ++j)
        if (!c.holds.held[j]) moved[j] = 0;
      // request = -cut kLegLimitRequest gradient, cut in (0, 1]; where cut < 1 the leg moves
      // exactly kLegRequestShare of the way to phi's least value along it, and never further.
      const double cut = request.norm() / (kLegLimitRequest * gradient.norm());
      EXPECT_LE(cut, 1 + 1e-4) << "cycle " << k;
      EXPECT_LE((request + cut * kLegLimitRequest * gradient).norm(), 1e-4 * request.norm()) << "cycle " << k;
      const double towards_least = kLegRequestShare * into_bands(model, q, hold, c.locked).dot(moved);
      EXPECT_LE(moved.squaredNorm(), towards_least * (1 + 1e-3)) << "cycle " << k;
      if (cut < 1 - 1e-4) {
        ++cut_requests;
        EXPECT_NEAR(moved.squaredNorm(), towards_least, 1e-3 * towards_least) << "cycle " << k;
      }
    }
  }
  // Not vacuous: the left hip spends part of the first two episodes within the band, the knee
  // part of the third; some requests are cut, some whole.
  EXPECT_GE(asked, 10);
  EXPECT_GE(knee_asked, 3);
  EXPECT_GE(cut_requests, 1);
  EXPECT_LT(cut_requests, asked);
}

// Low targets beside the right foot, with the chest's yaw locked (and the right shoulder's
// pitch): the default gains straightened the held knee to 0.054-0.060 rad before it had a band;
// with the cut request the knee comes to 0.19-0.20 rad, inside its band and beyond its approach
// reach's 0.1.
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
    const double least = least_angle(e, hold.leg[3]);
    EXPECT_GT(least, kKneeNearest) << target.transpose();
    EXPECT_LT(least, kKneeStretchBand) << target.transpose();  // it comes into its band
    EXPECT_LE(knee_approach(e, hold).beyond_reach, kApproachSlackInTest) << target.transpose();
  }
}

// A champion (tests/data) on the held-out low target beside the right foot, as `reach` runs it
// (bodies kept apart), recorded, with its motion's metrics.
struct ChampionRun {
  Robot robot = load_robot("hrp2");
  Controller controller;
  Episode episode;
  MotionMetrics metrics;
};

ChampionRun run_champion(const std::string& gains_file, const std::vector<std::string>& failed) {
  ChampionRun run;
  run.robot.self_collision = true;
  const Gains gains = read_gains(run.robot, std::string(JOINTLY_TEST_DATA) + "/" + gains_file);
  const Eigen::VectorXd q0 = posture(run.robot, run.robot.start_posture);
  run.controller = stance_controller(run.robot, q0, gains, joint_indices(run.robot, failed, "test"));
  EpisodeOptions options;
  options.max_cycles = 2000;
  options.record = true;
  const Task task = point_task(Vec3(0.2, -0.3, 0.1));
  MetricsRecorder recorder(run.robot.model, run.controller.period, task);
  run.episode = run_episode(run.robot.model, run.controller, q0, task, options,
                            [&recorder](const CycleState& s) { recorder.observe(s); });
  run.metrics = recorder.metrics();
  return run;
}

// The energy preset's champion of seed 1, with the chest's yaw failed: the held knee went down to
// 0.058 rad, and it and the ankle's pitch turned 30 and 26 times a second (chatter 2.21, worst
// joint 30.4). Now within both of issue 6's bounds: 0.20 and 1.24.
TEST(LegRequest, AChampionsHeldKneeAndAnkleNoLongerTurnAtItsStretch) {
  const ChampionRun run = run_champion("energy_champion_seed1.json", {"CHEST_JOINT0"});
  const HoldModel& hold = run.controller.holds.feet.front();
  EXPECT_EQ(run.episode.outcome, Outcome::reached);
  EXPECT_GT(least_angle(run.episode, hold.leg[3]), kKneeNearest);
  EXPECT_LE(knee_approach(run.episode, hold).beyond_reach, kApproachSlackInTest);
  EXPECT_LE(run.metrics.chatter, 0.5);
  EXPECT_LE(run.metrics.chatter_worst_joint, 3.0);
}

// The time preset's champion of seed 1 (evolved before the request was cut): its hip steps close
// in on the held knee's stretch as fast as the veto lets them (14 mrad a cycle near 0.1 rad before
// it had the approach reach), and the knee comes within 3 % of its reach in some cycle, never
// beyond it; no leg joint closes on a limit faster than its reach either.
TEST(LegRequest, TheVetoHoldsTheKneesApproachToItsStretchAtItsReach) {
  const ChampionRun run = run_champion("time_champion_seed1.json", {});
  const HoldModel& hold = run.controller.holds.feet.front();
  EXPECT_EQ(run.episode.outcome, Outcome::reached);
  EXPECT_GT(least_angle(run.episode, hold.leg[3]), kKneeNearest);
  const Approach knee = knee_approach(run.episode, hold);
  EXPECT_LE(knee.beyond_reach, kApproachSlackInTest);
  EXPECT_GT(knee.largest_share, 0.97);
  EXPECT_LE(beyond_limit_reach(run.robot.model, run.episode, hold), kApproachSlackInTest);
}

// The energy preset's champion of seed 1 evolved when only the knee had an approach reach, with
// the chest's yaw failed: its hip steps carried the held hip's yaw onto its limit (-0.5236 rad).
// There the exact closure of the veto's first-order step took the yaw past its limit in most
// cycles; the halved steps, and where they failed the carriers' steps one at a time, turned the
// knee back and forth 11.95 times a second. Now the yaw closes on its limit at its approach reach
// and stops kLimitNearest short of it; the worst joint turns 3.97 times a second.
TEST(LegRequest, TheVetoHoldsTheHipsYawOffItsLimitAtItsReach) {
  const ChampionRun run = run_champion("energy_champion_seed1_knee_veto.json", {"CHEST_JOINT0"});
  const HoldModel& hold = run.controller.holds.feet.front();
  const int yaw = hold.leg[0];
  const double lower = run.robot.model.joints[yaw].lower;
  EXPECT_EQ(run.episode.outcome, Outcome::reached);
  const double nearest = least_angle(run.episode, yaw) - lower;
  EXPECT_GT(nearest, kLimitNearest - 1e-4);
  EXPECT_LT(nearest, 1.01 * kLimitNearest);  // it does come as near as that
  const Approach yaw_approach = approach(run.episode, yaw, lower, 1, kLimitNearest);
  EXPECT_GT(yaw_approach.largest_share, 0.9);
  EXPECT_LE(beyond_limit_reach(run.robot.model, run.episode, hold), kApproachSlackInTest);
  EXPECT_LE(run.metrics.chatter_worst_joint, 6.0);  // half of what it was
}

}  // namespace
}  // namespace jointly
