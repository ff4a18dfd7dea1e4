// The balance zone (controller.hpp, SharedState::balance_zone): the approach speed every agent
// reads is the moving average of the shared target distance's decrease, recomputed here from the
// distances an episode hands its observer (not across a stall detour's change of target); the
// zone narrows in exactly the cycles after one whose approach speed, averaged over a full window
// of kApproachCycles cycles or more, was below kStallSpeed, or
// below its target distance over kArrivalHorizon, with no body within the clearance zone (no
// speed control here), by kZoneNarrowing down to kNarrowestBalanceZone; a hand that never slows
// keeps the zone at 1 (so eq. 4 blends as before); and where it narrows, the targets that stalled
// or crawled with the old rules are reached on a held foot, inside the support polygon.
#include <jointly/core/controller.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace jointly {
namespace {

// The period of the episodes' controller (stance_controller's default).
const double kEpisodePeriod = Controller{}.period;

struct ZoneSample {
  Vec3 target = Vec3::Zero();  // the shared target: a stall detour's point while one lasts
  double target_distance = 0;
  double approach_speed = 0;
  double balance_zone = 0;
  int approach_samples = 0;
  bool slowed_by_clearance = false;
};

std::vector<ZoneSample> watch(const Vec3& target, const std::vector<std::string>& failed, Episode& episode,
                              const testing::Hrp2Stance& hrp2 = testing::hrp2()) {
  std::vector<ZoneSample> samples;
  const auto observe = [&samples](const CycleState& s) {
    const SharedState& shared = s.agents.shared;
    samples.push_back({shared.target, shared.target_distance, shared.approach_speed, shared.balance_zone,
                       shared.approach_samples, s.clearance.priority > 0});
  };
  episode = hrp2.reach(point_task(target), joint_indices(hrp2.robot, failed, "test"), observe);
  return samples;
}

// The zone every cycle, and the approach speed the cycle before narrowed it, against the rule.
void expect_rule_followed(const std::vector<ZoneSample>& samples, double period) {
  ASSERT_GE(samples.size(), 2u);
  EXPECT_TRUE(std::isinf(samples[0].approach_speed));
  EXPECT_EQ(samples[0].balance_zone, 1.0);
  double approach = (samples[0].target_distance - samples[1].target_distance) / period;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const double before = samples[k - 1].balance_zone;
    const double narrowed = std::max(kNarrowestBalanceZone, before * kZoneNarrowing);
    if (samples[k].target != samples[k - 1].target) {
      // A detour began or ended after cycle k - 1 was observed: its step and cycle k's average
      // read the distance to the new target, which no observer sees. Take up the average again.
      approach = samples[k].approach_speed;
      ASSERT_TRUE(samples[k].balance_zone == before || samples[k].balance_zone == narrowed) << "cycle " << k;
      continue;
    }
    if (k > 1) approach += ((samples[k - 1].target_distance - samples[k].target_distance) / period - approach) / kApproachCycles;
    ASSERT_NEAR(samples[k].approach_speed, approach, 1e-9 * std::max(1.0, std::abs(approach))) << "cycle " << k;
    const double slow = std::max(kStallSpeed, samples[k - 1].target_distance / kArrivalHorizon);
    // The average is judged once it holds a full window (the hand starts from rest).
    ASSERT_EQ(samples[k].approach_samples, samples[k - 1].approach_samples + 1) << "cycle " << k;
    const bool full_window = samples[k - 1].approach_samples >= kApproachCycles;
    const bool stalled = samples[k - 1].approach_speed < slow && full_window && !samples[k - 1].slowed_by_clearance;
    const double expected = stalled ? narrowed : before;
    ASSERT_EQ(samples[k].balance_zone, expected) << "cycle " << k;
  }
}

TEST(BalanceZone, StaysWholeWhileTheHandClosesOnItsTarget) {
  // The paper's support leg: with the profile's, the arm and the chest alone crawl to the floor
  // target's stall, and the zone narrows as the leg joins.
  Episode e;
  const std::vector<ZoneSample> samples = watch(Vec3(0.25, -0.15, 0.05), {}, e, testing::hrp2_paper_leg());
  EXPECT_EQ(e.outcome, Outcome::reached);
  expect_rule_followed(samples, kEpisodePeriod);
  for (const ZoneSample& s : samples) ASSERT_EQ(s.balance_zone, 1.0);
}

// Two trials of `jointly tolerance` (seed 1; both targets oracle-certified) that stalled 1.1 and
// 1.25 cm short with the zone fixed at 1: five and twelve locked joints.
TEST(BalanceZone, NarrowsOnlyInAStallAndThenTheTargetIsReached) {
  struct Trial {
    Vec3 target;
    std::vector<std::string> failed;
  };
  const Trial trials[] = {
      {{0.181474107, -0.1992892456, 0.5047339946}, {"RLEG_JOINT3", "RLEG_JOINT2", "RLEG_JOINT0", "LARM_JOINT5", "RARM_JOINT5"}},
      {{0.2953909402, -0.05973764261, 0.4960861885},
       {"RLEG_JOINT4", "RLEG_JOINT3", "RLEG_JOINT0", "HEAD_JOINT1", "LARM_JOINT0", "LARM_JOINT1", "LARM_JOINT3",
        "LARM_JOINT6", "RARM_JOINT0", "RARM_JOINT1", "RARM_JOINT4", "RARM_JOINT6"}},
  };
  for (const Trial& t : trials) {
    Episode e;
    const std::vector<ZoneSample> samples = watch(t.target, t.failed, e);
    const std::string what = std::to_string(t.failed.size()) + " locked";
    expect_rule_followed(samples, kEpisodePeriod);
    EXPECT_LT(samples.back().balance_zone, 1.0) << what;  // not vacuous: the hand did stall
    EXPECT_EQ(e.outcome, Outcome::reached) << what;
    EXPECT_GT(e.min_support_margin, 0.0) << what;
    EXPECT_LT(e.max_foot_slip, 1e-3) << what;
    EXPECT_LT(e.max_foot_tilt, 0.01) << what;
  }
}

// A seed 1, k = 1 trial of `jointly tolerance` (oracle-certified from the start posture) whose hand
// crawled at 3-5 mm/s over its last 6 s and ran to the cycle limit 1.45 cm short while the zone
// narrowed on stalls alone. The zone must narrow in a cycle whose approach
// speed is above kStallSpeed (the crawl rule itself), and the target is then reached.
TEST(BalanceZone, NarrowsWhileTheHandCrawlsAndThenTheTargetIsReached) {
  Episode e;
  const std::vector<ZoneSample> samples = watch({0.38419102821564605, -0.31457452500729166, 0.18365895375271074}, {"RLEG_JOINT2"}, e);
  expect_rule_followed(samples, kEpisodePeriod);
  bool narrowed_in_a_crawl = false;
  for (std::size_t k = 1; k < samples.size(); ++k)
    narrowed_in_a_crawl |= samples[k].balance_zone < samples[k - 1].balance_zone && samples[k - 1].approach_speed >= kStallSpeed;
  EXPECT_TRUE(narrowed_in_a_crawl);
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_GT(e.min_support_margin, 0.0);
  EXPECT_LT(e.max_foot_slip, 1e-3);
  EXPECT_LT(e.max_foot_tilt, 0.01);
}

}  // namespace
}  // namespace jointly
