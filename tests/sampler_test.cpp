// The workspace sampler and resampled episodes: every sampled target is the hand point of a
// posture that the oracle's forward-kinematics judge accepts (held sole in place, limits, COM
// 1 cm inside), in the box; draws are a function of (seed, stream); the held-out stream never
// meets a training draw; the failure sets come from the pool within the count.
#include "support/hrp2_episodes.hpp"

#include <jointly/fitness/reachability.hpp>
#include <jointly/fitness/sampler.hpp>

#include <gtest/gtest.h>

#include <set>

namespace jointly {
namespace {

TEST(Sampler, EveryTargetIsTheHandPointOfACertifiedPosture) {
  const testing::Hrp2Stance& h = testing::hrp2();
  const SampleSpec box;
  const std::vector<SampledTarget> targets = sample_targets(h.robot, h.q0, box.low, box.high, 20, 7, 0);
  ASSERT_EQ(targets.size(), 20u);
  OracleOptions judge;
  judge.support_margin = kSupportMargin;
  for (const SampledTarget& t : targets) {
    const PostureCheck check = check_posture(h.robot, h.q0, {}, t.posture, t.target);
    EXPECT_TRUE(check.reaches(judge)) << t.target.transpose();
    EXPECT_LT(check.hand_distance, 1e-12);
    EXPECT_LE(check.foot_position, 1e-6);
    EXPECT_GE(check.support_margin, kSupportMargin);
    EXPECT_TRUE(check.within_limits);
    EXPECT_TRUE((t.target.array() >= box.low.array()).all() && (t.target.array() <= box.high.array()).all());
  }
  // The postures are not the start posture nudged: the hand points spread over the box.
  double lowest = 1e9, highest = -1e9;
  for (const SampledTarget& t : targets) lowest = std::min(lowest, t.target.z()), highest = std::max(highest, t.target.z());
  EXPECT_GT(highest - lowest, 0.2);
}

TEST(Sampler, DrawsDependOnSeedAndStreamOnly) {
  const testing::Hrp2Stance& h = testing::hrp2();
  const SampleSpec box;
  const auto a = sample_targets(h.robot, h.q0, box.low, box.high, 3, 5, 2), b = sample_targets(h.robot, h.q0, box.low, box.high, 3, 5, 2);
  const auto other = sample_targets(h.robot, h.q0, box.low, box.high, 3, 5, 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a[k].target, b[k].target);
    EXPECT_NE(a[k].target, other[k].target);
  }
}

TEST(Sampler, HeldOutStreamNeverMeetsATrainingDraw) {
  const testing::Hrp2Stance& h = testing::hrp2();
  Scenario s;
  s.sample.targets = 4;
  s.sample.failures_min = 1;
  s.sample.failures_max = 2;
  s.sample.pool = {"RARM_JOINT3", "CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0"};
  const std::vector<int> pool = joint_indices(h.robot, s.sample.pool, "test");
  std::set<std::vector<double>> training;
  for (std::uint64_t g = 0; g < 30; ++g)
    for (const EpisodeSpec& e : sampled_episodes(h.robot, h.q0, s, 11, g)) {
      const Vec3& t = e.task.waypoints.back();
      training.insert({t.x(), t.y(), t.z()});
      EXPECT_GE(e.failed.size(), 1u);
      EXPECT_LE(e.failed.size(), 2u);
      for (int j : e.failed) EXPECT_NE(std::find(pool.begin(), pool.end(), j), pool.end());
    }
  EXPECT_EQ(training.size(), 120u);  // no two generations drew the same target either
  for (const EpisodeSpec& e : sampled_episodes(h.robot, h.q0, s, 11, kHeldoutStream)) {
    const Vec3& t = e.task.waypoints.back();
    EXPECT_EQ(training.count({t.x(), t.y(), t.z()}), 0u);
  }
}

}  // namespace
}  // namespace jointly
