// Braking for the target (Controller::brakes_for_target, controller.hpp): on its way to where the
// hand stops, a free agent's step the target's way is no larger than sqrt(2 a_max T^2 d_i), d_i the
// agent's distance to where the hand, moved by it alone, comes nearest the target. Checked on
// recorded episodes against d_i measured anew by finite differences of the forward kinematics, and
// on near targets, where a fast champion's joints used to speed on and turn back.
#include "support/hrp2_episodes.hpp"
#include "support/hrp2_gain_problem.hpp"

#include <jointly/core/error.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/robots/builtin.hpp>
#include <jointly/runs/run_config.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace jointly {
namespace {

using testing::Hrp2Stance;

Hrp2Stance stance_braking(bool brakes) {
  Robot robot = load_robot("hrp2");
  robot.brakes_for_target = brakes;
  return Hrp2Stance(std::move(robot));
}

// The hand at q with joint i turned by dq, from the forward kinematics alone.
Vec3 hand_turned(const Model& model, const BodyPoint& hand, Eigen::VectorXd q, int i, double dq) {
  Data data = make_data(model);
  q[i] += dq;
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  return world_point(model, data, hand);
}

// How far joint i must turn, alone, for the hand to come nearest `target` along the line it moves
// the hand on at q: the hand's motion per radian from central differences, not the agents' sweep.
double distance_to_closest_approach(const Model& model, const BodyPoint& hand, const Eigen::VectorXd& q, int i,
                                    const Vec3& target) {
  constexpr double h = 1e-6;
  const Vec3 w = (hand_turned(model, hand, q, i, h) - hand_turned(model, hand, q, i, -h)) / (2 * h);
  return w.squaredNorm() > 0 ? std::abs((hand_turned(model, hand, q, i, 0) - target).dot(w)) / w.squaredNorm() : 0.0;
}

struct BrakingTally {
  int at_cap = 0;  // steps the target's way that the bound held (within 1 % of it)
  int beyond = 0;  // steps the target's way beyond it
};

// Every free arm and chest agent's step the target's way, against the braking bound. The support
// leg's joints may wait for a stall with no target part (controller.hpp), and the held leg follows
// its closure: neither is checked.
BrakingTally check_braking(const Hrp2Stance& stance, const Vec3& target) {
  const Model& model = stance.robot.model;
  const Controller c = stance_controller(stance.robot, stance.q0, stance.robot.default_gains);
  const Episode e = stance.reach(target);
  BrakingTally tally;
  for (std::size_t k = 0; k + 1 < e.trace.size(); ++k) {
    if (e.trace[k].detour != 0) continue;  // the hand passes through a detour: no braking
    const Eigen::VectorXd& q = e.trace[k].q;
    const double to_target = (e.trace[k].hand - target).norm();
    for (int i = 0; i < model.size(); ++i) {
      if (c.holds.held[i] || c.holds.carries_hips[i]) continue;
      const double dq = e.trace[k + 1].q[i] - q[i];
      if (dq == 0 || to_target < 1e-9) continue;
      // The target's way: the step brings the hand nearer to first order.
      const double nearer = (hand_turned(model, c.hand, q, i, dq > 0 ? 1e-7 : -1e-7) - target).norm();
      if (nearer >= (hand_turned(model, c.hand, q, i, 0) - target).norm()) continue;
      const double a = model.joints[i].max_acceleration * c.period * c.period;
      const double bound = std::sqrt(2 * a * distance_to_closest_approach(model, c.hand, q, i, target));
      if (std::abs(dq) > bound * (1 + 1e-6) + 1e-12)
        ++tally.beyond;
      else
        tally.at_cap += std::abs(dq) > 0.99 * bound;
    }
  }
  return tally;
}

const std::vector<Vec3> kBrakingTargets = {{0.3, -0.3, 0.8}, {0.45, -0.2, 0.7}, {0.22, -0.3, 0.63}, {0.15, -0.45, 1.0}};

TEST(Braking, NoAgentStepsTheTargetsWayFasterThanItCouldStopBeforeItsClosestApproach) {
  const Hrp2Stance braking = stance_braking(true), speeding = stance_braking(false);
  BrakingTally with, without;
  for (const Vec3& target : kBrakingTargets) {
    const BrakingTally t = check_braking(braking, target), u = check_braking(speeding, target);
    EXPECT_EQ(t.beyond, 0) << target.transpose();
    with.at_cap += t.at_cap;
    without.beyond += u.beyond;
  }
  // Not vacuous: the bound holds steps back, and the paper's agents, speeding on, break it
  // (measured: 1238 steps at the bound, 843 beyond it).
  EXPECT_GT(with.at_cap, 500);
  EXPECT_GT(without.beyond, 500);
}

// Targets 15-25 cm from the start hand of the sampled held-out stream (`compare --heldout-seed
// 100`), where the time preset's champions read beyond issue 6's bounds: in half a second a joint
// sped on past its closest approach and turned back once or twice.
const std::vector<Vec3> kNearTargets = {
    {0.311, -0.449, 0.695}, {0.342, -0.335, 0.661}, {0.162, -0.298, 0.622}, {0.153, -0.394, 0.626},
    {0.216, -0.295, 0.632}, {0.246, -0.281, 0.754}, {0.420, -0.363, 0.746}, {0.209, -0.312, 0.718},
    {0.339, -0.394, 0.721}, {0.193, -0.365, 0.631}, {0.270, -0.340, 0.660}, {0.304, -0.229, 0.773}};

// The time champion of seed 1 on them, braking and as in the paper: the same targets reached, and
// none beyond the bounds where the paper's agents leave 4 of the 12 beyond.
TEST(Braking, AFastChampionReachesNearTargetsWithFewerTurns) {
  const auto beyond_bounds = [](bool brakes, int& reached) {
    Robot robot = load_robot("hrp2");
    robot.brakes_for_target = brakes;
    const Gains gains = read_gains(robot, std::string(JOINTLY_TEST_DATA) + "/time_champion_seed1.json");
    const Evaluator evaluator(robot, testing::few_targets("near", kNearTargets), FitnessKind::chatter);
    int beyond = 0;
    for (const EpisodeSpec& spec : evaluator.episodes()) {
      const EpisodeResult r = evaluator.run(gains, spec);
      reached += r.outcome == Outcome::reached;
      beyond += r.metrics.chatter > 0.5 || r.metrics.chatter_worst_joint > 3.0;
    }
    return beyond;
  };
  int reached_braking = 0, reached_speeding = 0;
  const int braking = beyond_bounds(true, reached_braking), speeding = beyond_bounds(false, reached_speeding);
  EXPECT_EQ(reached_braking, static_cast<int>(kNearTargets.size()));
  EXPECT_EQ(reached_speeding, reached_braking);
  EXPECT_GE(speeding, 3);
  EXPECT_EQ(braking, 0);
}

// The profile's key sets it, the stance controller carries it, and it is off without the key (a
// URDF alone, the built-in HRP-2); anything but "on" or "off" is an InputError naming the key.
TEST(Braking, TheProfileSetsItAndTheStanceControllerCarriesIt) {
  const std::string dir = ::testing::TempDir();
  // Files of its own: ctest runs the other profile tests at the same time.
  std::ofstream(dir + "/braking_hrp2.urdf") << builtin_hrp2_urdf();
  std::ofstream(dir + "/braking_on.json") << R"({"urdf": "braking_hrp2.urdf", "braking": "on"})";
  std::ofstream(dir + "/braking_bad.json") << R"({"urdf": "braking_hrp2.urdf", "braking": "yes"})";
  const Robot on = load_robot("", dir + "/braking_on.json");
  EXPECT_TRUE(on.brakes_for_target);
  EXPECT_TRUE(stance_controller(on, Eigen::VectorXd::Zero(on.model.size()), on.default_gains).brakes_for_target);
  EXPECT_FALSE(load_robot(dir + "/braking_hrp2.urdf").brakes_for_target);
  EXPECT_FALSE(load_robot("hrp2").brakes_for_target);
  try {
    load_robot("", dir + "/braking_bad.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("braking"), std::string::npos) << e.what();
  }
}

// A run config's key overrides the profile's, for every episode of the run.
TEST(Braking, TheRunConfigSetsIt) {
  Json config = read_json_file(JOINTLY_CONFIGS "/smoke.json");
  EXPECT_FALSE(load_robot(parse_run_config(config, "smoke.json", JOINTLY_CONFIGS)).brakes_for_target);
  config["braking"] = "on";
  EXPECT_TRUE(load_robot(parse_run_config(config, "smoke.json", JOINTLY_CONFIGS)).brakes_for_target);
}

}  // namespace
}  // namespace jointly
