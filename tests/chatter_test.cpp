// Smooth motion: an agent whose fixed gain overshoots its minimum damps itself out (a hand-made
// pendulum), the locked-shoulder episode of issue 6 no longer oscillates, the default gains on
// the preset scenarios stay within the chatter measured when the damping came in, and damping the
// whole step (balance part included) calms the obstacle, trajectory and speed scenarios.
#include "support/hinge_model.hpp"
#include "support/hrp2_episodes.hpp"

#include <jointly/fitness/fitness.hpp>
#include <jointly/fitness/metrics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace jointly {
namespace {

// One hinge about z at the origin, the hand 0.5 m along x; no support polygon, so the target is
// the only objective.
Model arm() { return testing::one_hinge("arm", Vec3::UnitZ(), 1.0, Vec3(0.25, 0, 0)); }

// With alpha = 1 eq. 4 asks 0.5 rad a cycle of the hinge (|d eps / dq| is the 0.5 m lever),
// clamped to the 3 rad/s speed limit: 15 mrad, 7.5 mm of hand motion, so the paper's fixed gain
// jumps from one side of the target to the other on every cycle and never gets within 1 mm of it.
Controller overshooting_hinge(const Model& model) {
  return make_controller(model, {0, Vec3(0.5, 0, 0)}, {}, {}, uniform_gains(model, 1.0, 0.0));
}
const double kHingeTarget = 0.3001;  // rad; not a whole number of steps from 0
Vec3 hinge_target() { return {0.5 * std::cos(kHingeTarget), 0.5 * std::sin(kHingeTarget), 0}; }

TEST(Chatter, AnAgentWhoseGainOvershootsDampsItselfOut) {
  const Model model = arm();
  Controller c = overshooting_hinge(model);
  c.turn_demand = 0;  // the damping alone: every turn asked is taken at once
  const Vec3 target = hinge_target();
  CycleState s = make_cycle_state(model, Eigen::VectorXd::Zero(1));
  MetricsRecorder recorder(model, c.period, point_task(target));
  for (int k = 0; k < 60; ++k) {
    sense(model, c, target, s);
    recorder.observe(s);
    step(model, c, s);
  }
  sense(model, c, target, s);
  // Each turn halves the scale of the 0.5 rad asked: the step stays at the 15 mrad clamp for 5
  // turns (0.5 / 2^5 = 16 mrad), then halves from 7.8 mrad to below 0.1 mrad in 7 more: 13 turns
  // at most, against one every cycle without the damping.
  EXPECT_LT(s.agents.shared.target_distance, 1e-4);
  EXPECT_LE(recorder.metrics().chatter * recorder.metrics().time, 13);
  EXPECT_GE(recorder.metrics().chatter * recorder.metrics().time, 1);  // it did overshoot
}

// The turn demand on the same hinge, recomputed from what the agent shows of itself: the step it
// was asked (its damping scale times eq. 4's), and the direction of its last step that was not 0.
// Asked against that direction, it holds still (a step of 0) until the asks add up to the demand or
// it has waited the longest hold, and it turns back then; asked its way, it moves. It turns no
// more often than with the damping alone, but takes longer to settle: within 400 cycles (200 are
// 0.2 mm short), since each of the last, small corrections waits for the longest hold.
TEST(Chatter, AnAgentTurnsBackOnlyOnceAskedFirmlyEnoughOrLongEnough) {
  const Model model = arm();
  const Controller c = overshooting_hinge(model);
  ASSERT_EQ(c.turn_demand, kTurnDemand);  // the controller's own default
  const Vec3 target = hinge_target();
  CycleState s = make_cycle_state(model, Eigen::VectorXd::Zero(1));
  MetricsRecorder recorder(model, c.period, point_task(target));
  double heading = 0, asked_against = 0;
  int cycles_against = 0, holds = 0, turns_after_a_hold = 0;
  for (int k = 0; k < 400; ++k) {
    sense(model, c, target, s);
    recorder.observe(s);
    step(model, c, s);
    const double asked = s.agents.step_scale[0] * -c.gains.alpha_target[0] * s.agents.grad_target[0];
    const double dq = s.agents.step[0];
    if (asked * heading >= 0) {
      asked_against = 0;
      cycles_against = 0;
      ASSERT_EQ(dq == 0, asked == 0) << "cycle " << k;
    } else {
      asked_against += std::abs(asked);
      ++cycles_against;
      const bool hold = asked_against < c.turn_demand && cycles_against * c.period <= c.longest_turn_hold;
      ASSERT_EQ(dq == 0, hold) << "cycle " << k << ": asked " << asked << ", " << asked_against << " against";
      if (hold) ++holds;
      if (!hold && cycles_against > 1) ++turns_after_a_hold;
    }
    if (dq != 0) heading = dq > 0 ? 1 : -1;
  }
  sense(model, c, target, s);
  EXPECT_GT(holds, 0);
  EXPECT_GT(turns_after_a_hold, 0);  // not vacuous: it waited, then turned
  EXPECT_LT(s.agents.shared.target_distance, 1e-4);
  EXPECT_LE(recorder.metrics().chatter * recorder.metrics().time, 13);
}

// The turn demand on HRP-2 (Robot::turn_demand, the profile's "turn_demand"): every path of the
// trajectory presets is still followed to its end, each within issue 6's bounds (0.5 reversals per
// joint per second, 3 on the worst joint), where turning at once leaves some beyond; round
// obstacles, every task is still reached, and fewer are beyond the bounds.
TEST(Chatter, TheTurnDemandKeepsThePresetPathsWithinTheBoundsAndCalmsTheObstacleTasks) {
  const Robot& demanding = testing::hrp2().robot;
  ASSERT_EQ(demanding.turn_demand, kTurnDemand);
  Robot at_once = demanding;
  at_once.turn_demand = 0;
  const auto beyond = [](const EpisodeResult& r) { return r.metrics.chatter > 0.5 || r.metrics.chatter_worst_joint > 3.0; };
  int paths_beyond_at_once = 0, tasks_beyond = 0, tasks_beyond_at_once = 0;
  for (const char* name : {"hrp2_trajectory_train.json", "hrp2_trajectory_heldout.json", "hrp2_obstacles_train.json",
                           "hrp2_obstacles_heldout.json"}) {
    const Scenario scenario = load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name);
    const bool paths = std::string(name).find("trajectory") != std::string::npos;
    const Evaluator demands(demanding, scenario, FitnessKind::chatter), turns(at_once, scenario, FitnessKind::chatter);
    for (const EpisodeSpec& spec : demands.episodes()) {
      const EpisodeResult r = demands.run(demanding.default_gains, spec), now = turns.run(at_once.default_gains, spec);
      EXPECT_EQ(r.outcome, Outcome::reached) << name;
      EXPECT_EQ(now.outcome, Outcome::reached) << name;
      if (paths) {
        EXPECT_FALSE(beyond(r)) << name << ": chatter " << r.metrics.chatter << ", worst joint " << r.metrics.chatter_worst_joint;
        paths_beyond_at_once += beyond(now);
      } else {
        tasks_beyond += beyond(r);
        tasks_beyond_at_once += beyond(now);
      }
    }
  }
  EXPECT_GE(paths_beyond_at_once, 2);
  EXPECT_LT(tasks_beyond, tasks_beyond_at_once);
}

TEST(Chatter, ALockedShoulderNoLongerMakesTheBodyOscillate) {
  // Issue 6: with RARM_JOINT1 locked the hand is left to the legs and the chest, whose long
  // levers overshot the target every cycle: 89 reversals a second on the worst joint, 53 on
  // average over all 30, and 48 kJ. Now 9.6, 2.5 and 154 J.
  const auto& h = testing::hrp2();
  const Controller c = stance_controller(h.robot, h.q0, h.robot.default_gains, {h.joint("RARM_JOINT1")});
  const Vec3 target(0.26, -0.60, 1.33);
  MetricsRecorder recorder(h.robot.model, c.period, point_task(target));
  const Episode e = run_episode(h.robot.model, c, h.q0, target, {},
                                [&recorder](const CycleState& s) { recorder.observe(s); });
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_LT(recorder.metrics().energy, 1000.0);
  EXPECT_LT(recorder.metrics().chatter, 5.0);
  EXPECT_LT(recorder.metrics().chatter_worst_joint, 25.0);
}

// What a failing expectation names: the scenario file, the target and how many joints failed.
std::string episode_name(const char* scenario, const EpisodeSpec& spec) {
  const Vec3& target = spec.task.target();
  return std::string(scenario) + " towards (" + std::to_string(target.x()) + ", " + std::to_string(target.y()) + ", " +
         std::to_string(target.z()) + "), " + std::to_string(spec.failed.size()) + " failed";
}

TEST(Chatter, DefaultGainsOnThePresetScenarios) {
  // Measured when the damping came in, with the paper's support leg: at most 0.37 and 3.5 on the
  // episodes longer than 1 s, 3.7 and 20 on any (9 of the 26 episodes met the issue's bounds);
  // these bounds keep it from creeping back. With the profile's waiting leg every episode of the
  // first two meets the issue's bounds (support_leg_test.cpp).
  const auto& h = testing::hrp2();
  for (const char* name : {"hrp2_train.json", "hrp2_heldout.json", "hrp2_smoke.json"}) {
    const Evaluator evaluator(h.robot, load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name), FitnessKind::chatter);
    for (const EpisodeSpec& spec : evaluator.episodes()) {
      const EpisodeResult r = evaluator.run(h.robot.default_gains, spec);
      const std::string what = episode_name(name, spec);
      EXPECT_EQ(r.outcome, Outcome::reached) << what;
      const bool long_episode = r.metrics.time > 1.0;
      EXPECT_LE(r.metrics.chatter, long_episode ? 0.5 : 4.0) << what;
      EXPECT_LE(r.metrics.chatter_worst_joint, long_episode ? 4.5 : 21.0) << what;
    }
  }
}

TEST(Chatter, DampingTheWholeStepCalmsObstacleTrajectoryAndSpeedScenarios) {
  // Near a body the target, clearance and balance parts of a knee's step cancel to a sum that
  // flips every cycle; a waypoint switch makes the target's part jump against a balance part that
  // holds the knee; a speed-controlled hand that stalls dithers. Damping only the target and
  // clearance parts (issue 6's first fix) left, with the default gains, a mean chatter over the
  // episodes of 3.50 / 3.61 on the obstacle scenarios (training / held out), 4.46 / 7.37 on the
  // trajectory ones and 0.65 / 2.11 on the speed ones, and a worst joint of up to 110, 73 and 90
  // reversals a second. Damping the whole step: measured 1.41 / 1.62, 3.39 / 5.38, 0.25 / 0.17,
  // and worst joints up to 24.3, 43.6 and 9.3. The bounds below leave a margin over those, well
  // under the old figures; every episode still ends as it did, or is now reached. The speed
  // scenarios' low targets, which crawled at the edge of a stall (a worst joint of up to 13.2),
  // are reached within the issue's bounds since the distributed speed law scales the hand's
  // motion as a whole (the next test holds every speed episode to them).
  struct Bound {
    const char* scenario;
    int reached;  // as many as before the whole step was damped, or more
    double mean_chatter, worst_joint;
  };
  const auto& h = testing::hrp2();
  for (const Bound& b : {Bound{"hrp2_obstacles_train.json", 20, 1.8, 30.0}, Bound{"hrp2_obstacles_heldout.json", 8, 2.0, 22.0},
                         Bound{"hrp2_trajectory_train.json", 30, 4.0, 28.0}, Bound{"hrp2_trajectory_heldout.json", 10, 6.0, 55.0},
                         Bound{"hrp2_speed_train.json", 8, 0.5, 4.0}, Bound{"hrp2_speed_heldout.json", 8, 0.5, 4.0}}) {
    const Evaluator evaluator(h.robot, load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + b.scenario), FitnessKind::chatter);
    const Evaluation e = evaluator.evaluate(h.robot.default_gains);
    EXPECT_GE(e.reached, b.reached) << b.scenario;
    EXPECT_EQ(e.collided, 0) << b.scenario;
    EXPECT_LE(e.mean.chatter, b.mean_chatter) << b.scenario;
    EXPECT_LE(e.largest.chatter_worst_joint, b.worst_joint) << b.scenario;
  }
}

TEST(Chatter, EverySpeedControlledEpisodeIsReachedWithinTheIssuesBounds) {
  // Issue 6's goal, chatter <= 0.5 and <= 3 on the worst joint, on every episode of both speed
  // scenarios with the default gains: 16 episodes under the distributed law. The lowest targets,
  // (0.25, -0.15, 0.05) and (0.2, -0.3, 0.1), used to crawl for 10 s or more, or stall, while the
  // agents' coefficients drifted apart (speed.hpp: the law that left the holding agents alone).
  const auto& h = testing::hrp2();
  int episodes = 0;
  for (const char* name : {"hrp2_speed_train.json", "hrp2_speed_heldout.json"}) {
    const Evaluator evaluator(h.robot, load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name), FitnessKind::chatter);
    for (const EpisodeSpec& spec : evaluator.episodes()) {
      const EpisodeResult r = evaluator.run(h.robot.default_gains, spec);
      const std::string what = episode_name(name, spec);
      ++episodes;
      EXPECT_EQ(r.outcome, Outcome::reached) << what;
      EXPECT_LE(r.metrics.chatter, 0.5) << what;
      EXPECT_LE(r.metrics.chatter_worst_joint, 3.0) << what;
    }
  }
  EXPECT_EQ(episodes, 16);
}

}  // namespace
}  // namespace jointly
