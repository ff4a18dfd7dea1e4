// A support leg that waits for a stall (Controller::carriers_wait_for_stall, controller.hpp; the
// built-in HRP-2 profile's "support_leg": "on-stall"): the
// hand speed every agent reads is the moving average of the shared hand's motion, recomputed here
// from the hand positions an episode hands its observer; the hip carriers join the reach in
// exactly the cycle after one whose average, over a full window, was below kCarrierStallSpeed, or
// whose approach crawled as the balance zone judges it (its test recomputes that speed), and never
// leave it; a high target is reached by the arm and the chest alone, a floor target only
// once the leg has joined. On the point-target and trajectory presets the default gains then meet
// issue 6's chatter bounds in every point-target episode, where the paper's law (every agent
// pulls on the target from the start) does not; round obstacles it chatters less, and a hand
// stalled on a table top retreats and goes under it.
#include <jointly/core/controller.hpp>
#include <jointly/fitness/fitness.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace jointly {
namespace {

const double kEpisodePeriod = Controller{}.period;

struct LegSample {
  Vec3 hand = Vec3::Zero();
  double hand_speed_average = 0;
  int hand_speed_samples = 0;
  double target_distance = 0, approach_speed = 0;  // the balance zone's crawl (balance_zone_test.cpp)
  int approach_samples = 0;
  bool carriers_reach = false;
};

std::vector<LegSample> watch(const Vec3& target, Episode& episode) {
  std::vector<LegSample> samples;
  const auto observe = [&samples](const CycleState& s) {
    const SharedState& shared = s.agents.shared;
    samples.push_back({shared.hand, shared.hand_speed_average, shared.hand_speed_samples, shared.target_distance,
                       shared.approach_speed, shared.approach_samples, shared.carriers_reach});
  };
  episode = testing::hrp2().run(point_task(target), EpisodeOptions{}, {}, observe);
  return samples;
}

// The average and the flag every cycle against the rule; returns the cycle the leg joined (or -1).
int expect_rule_followed(const std::vector<LegSample>& samples) {
  EXPECT_GE(samples.size(), 2u);
  EXPECT_FALSE(samples[0].carriers_reach);
  EXPECT_EQ(samples[0].hand_speed_samples, 0);
  double average = 0;
  int joined = -1;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double speed = (samples[k].hand - samples[k - 1].hand).norm() / kEpisodePeriod;
    average = k == 1 ? speed : average + (speed - average) / kApproachCycles;
    EXPECT_EQ(samples[k].hand_speed_samples, static_cast<int>(k)) << "cycle " << k;
    EXPECT_NEAR(samples[k].hand_speed_average, average, 1e-9 * std::max(1.0, average)) << "cycle " << k;
    const LegSample& before = samples[k - 1];
    const bool slow_hand = before.hand_speed_samples >= kApproachCycles && before.hand_speed_average < kCarrierStallSpeed;
    const bool crawls = before.approach_samples >= kApproachCycles &&
                        before.approach_speed < std::max(kStallSpeed, before.target_distance / kArrivalHorizon);
    const bool stalled = slow_hand || crawls;
    EXPECT_EQ(samples[k].carriers_reach, before.carriers_reach || stalled) << "cycle " << k;
    if (samples[k].carriers_reach && !before.carriers_reach) joined = static_cast<int>(k);
  }
  return joined;
}

TEST(SupportLeg, TheBuiltInHrp2WaitsForAStall) { EXPECT_TRUE(testing::hrp2().robot.carriers_wait_for_stall); }

TEST(SupportLeg, AHighTargetIsReachedWithoutTheLeg) {
  Episode e;
  const std::vector<LegSample> samples = watch(Vec3(0.3, -0.3, 0.8), e);
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_EQ(expect_rule_followed(samples), -1);
}

TEST(SupportLeg, TheFloorTargetIsReachedOnceTheLegHasJoined) {
  Episode e;
  const std::vector<LegSample> samples = watch(Vec3(0.25, -0.15, 0.05), e);
  EXPECT_EQ(e.outcome, Outcome::reached);
  const int joined = expect_rule_followed(samples);
  EXPECT_GT(joined, static_cast<int>(kApproachCycles));  // not vacuous: the hand did stall first
  EXPECT_GT(e.min_support_margin, 0.0);
}

// Every episode of the point-target presets within issue 6's bounds (0.5 reversals per joint per
// second, 3 on the worst joint) and reached with a waiting leg; with the paper's law some are not.
TEST(SupportLeg, PointTargetPresetsMeetTheChatterBounds) {
  const Robot &waiting = testing::hrp2().robot, &always = testing::hrp2_paper_leg().robot;
  int beyond_with_the_papers_law = 0;
  for (const char* name : {"hrp2_train.json", "hrp2_heldout.json"}) {
    const Scenario scenario = load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name);
    const Evaluator papers(always, scenario, FitnessKind::chatter), waits(waiting, scenario, FitnessKind::chatter);
    for (const EpisodeSpec& spec : waits.episodes()) {
      const EpisodeResult r = waits.run(waiting.default_gains, spec);
      const std::string what = std::string(name) + " towards " + std::to_string(spec.task.target().x()) + " " +
                               std::to_string(spec.task.target().y()) + " " + std::to_string(spec.task.target().z());
      EXPECT_EQ(r.outcome, Outcome::reached) << what;
      EXPECT_LE(r.metrics.chatter, 0.5) << what;
      EXPECT_LE(r.metrics.chatter_worst_joint, 3.0) << what;
      const EpisodeResult p = papers.run(always.default_gains, spec);
      beyond_with_the_papers_law += p.metrics.chatter > 0.5 || p.metrics.chatter_worst_joint > 3.0;
    }
  }
  EXPECT_GE(beyond_with_the_papers_law, 6);
}

// The trajectory presets: every path still followed to its end, with less chatter than the
// paper's law.
TEST(SupportLeg, TrajectoryPresetsAreFollowedWithLessChatter) {
  const Robot &waiting = testing::hrp2().robot, &always = testing::hrp2_paper_leg().robot;
  for (const char* name : {"hrp2_trajectory_train.json", "hrp2_trajectory_heldout.json"}) {
    const Scenario scenario = load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name);
    const Evaluation papers = Evaluator(always, scenario, FitnessKind::chatter).evaluate(always.default_gains);
    const Evaluation waits = Evaluator(waiting, scenario, FitnessKind::chatter).evaluate(waiting.default_gains);
    EXPECT_EQ(waits.reached, papers.reached) << name;
    EXPECT_LT(waits.mean.chatter, 0.5 * papers.mean.chatter) << name;
    EXPECT_LT(waits.largest.chatter_worst_joint, papers.largest.chatter_worst_joint) << name;
  }
}

// Round obstacles the leg waits too: on the 28 preset obstacle tasks, with the bodies kept apart
// as `reach` and the presets keep them, every episode is still reached and within issue 6's
// bounds, where the paper's law (as every obstacle task ran before) leaves three beyond.
TEST(SupportLeg, ObstacleTasksAreReachedWithLessChatterThanWithThePapersLaw) {
  Robot waiting = testing::hrp2().robot, always = testing::hrp2_paper_leg().robot;
  waiting.self_collision = always.self_collision = true;
  const auto beyond = [](const EpisodeResult& r) { return r.metrics.chatter > 0.5 || r.metrics.chatter_worst_joint > 3.0; };
  int beyond_waiting = 0, beyond_with_the_papers_law = 0;
  for (const char* name : {"hrp2_obstacles_train.json", "hrp2_obstacles_heldout.json"}) {
    const Scenario scenario = load_scenario(std::string(JOINTLY_CONFIGS) + "/scenarios/" + name);
    const Evaluator papers(always, scenario, FitnessKind::chatter), waits(waiting, scenario, FitnessKind::chatter);
    for (const EpisodeSpec& spec : waits.episodes()) {
      const EpisodeResult r = waits.run(waiting.default_gains, spec), p = papers.run(always.default_gains, spec);
      EXPECT_EQ(r.outcome, Outcome::reached) << name;
      EXPECT_EQ(p.outcome, Outcome::reached) << name;
      beyond_waiting += beyond(r);
      beyond_with_the_papers_law += beyond(p);
    }
  }
  EXPECT_EQ(beyond_waiting, 0);
  EXPECT_GE(beyond_with_the_papers_law, 3);
}

// A waiting leg follows only the balance: where the COM is further from the support edge than from
// its centre (the balance part is 0) and the legs ask nothing of their hips, no hip carrier moves,
// however near the hand an obstacle is. The diagonal bar of the obstacle training scenario starts
// within the hand's clearance zone; taking the clearance step alone, the waiting knee and ankle
// swung the body away, and the task went beyond issue 6's bounds.
TEST(SupportLeg, AWaitingLegLeavesTheClearanceToTheOtherAgents) {
  const testing::Hrp2Stance& hrp2 = testing::hrp2();
  Task task = point_task(Vec3(0.3, -0.1, 0.9));
  task.obstacles.push_back(capsule(Vec3(0.1, -0.3, 0.8), Vec3(0.3, -0.1, 0.7), 0.03));
  struct Seen {
    // By what sense() saw, for the step that follows: the balance part is 0 and the legs ask
    // nothing, so only the clearance could move a waiting carrier.
    bool only_clearance_would_ask = false;
    bool carriers_reach = false;      // after the step before
    Eigen::VectorXd step;             // the step before
  };
  std::vector<Seen> seen;
  const auto observe = [&seen](const CycleState& s) {
    const SupportGeometry& g = s.agents.shared.support;
    const bool keeping_clear = s.clearance.priority > 0, nothing_requested = s.holds.carrier_request.isZero();
    seen.push_back({keeping_clear && nothing_requested && g.edge_distance >= g.centre_distance,
                    s.agents.shared.carriers_reach, s.agents.step});
  };
  const Episode e = hrp2.run(task, EpisodeOptions{}, {}, observe);
  EXPECT_EQ(e.outcome, Outcome::reached);
  const std::vector<char>& carriers = stance_controller(hrp2.robot, hrp2.q0, hrp2.robot.default_gains).holds.carries_hips;
  int checked = 0;
  for (std::size_t k = 1; k < seen.size(); ++k) {
    if (!seen[k - 1].only_clearance_would_ask || seen[k].carriers_reach) continue;
    ++checked;
    double others = 0;
    for (int i = 0; i < hrp2.robot.model.size(); ++i) {
      if (carriers[i]) EXPECT_EQ(seen[k].step[i], 0.0) << hrp2.robot.model.joints[i].name << " in cycle " << k - 1;
      else others = std::max(others, std::abs(seen[k].step[i]));
    }
    EXPECT_GT(others, 0.0) << "cycle " << k - 1;  // the arm and the chest keep clear
  }
  EXPECT_GT(checked, 20);
}

// The held-out table task: the arm and the chest alone bring the hand down on the table top,
// right above its target, and it stalls there; the episode sends it back to where it started
// (the retreat, episode.hpp), and with the leg joined it goes under the top to the target.
TEST(SupportLeg, AHandStalledOnATableTopRetreatsAndGoesUnderIt) {
  Task task = point_task(Vec3(0.3, -0.3, 0.35));
  const Vec3 top_centre(0.45, -0.3, 0.5), top_half(0.2, 0.25, 0.02);
  task.obstacles.push_back(box(top_centre, Mat3::Identity(), top_half));
  EpisodeOptions options;
  options.record = true;
  const Episode e = testing::hrp2().run(task, options);
  ASSERT_EQ(e.outcome, Outcome::reached);
  EXPECT_EQ(e.detours, 1);
  const auto first_retreat = std::find_if(e.trace.begin(), e.trace.end(), [](const CycleRecord& r) { return r.detour == 1; });
  ASSERT_NE(first_retreat, e.trace.end());
  const Vec3 stalled_at = first_retreat->hand;
  EXPECT_GT(stalled_at.z(), top_centre.z() + top_half.z());  // on the top
  EXPECT_GT(stalled_at.x(), top_centre.x() - top_half.x());  // and over it
  double nearest_start = 1e9;
  for (auto r = first_retreat; r != e.trace.end() && r->detour == 1; ++r)
    nearest_start = std::min(nearest_start, (r->hand - e.trace.front().hand).norm());
  // Back most of the way to where it started (the retreat ends within the switching radius of it,
  // or when the hand closes on it slower than kDetourPace), then on to the target.
  EXPECT_LT(nearest_start, 0.2 * (stalled_at - e.trace.front().hand).norm());
}

}  // namespace
}  // namespace jointly
