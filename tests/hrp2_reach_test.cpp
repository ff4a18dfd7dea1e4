// HRP-2 episodes: the agents reach targets over the workspace without falling and with the left
// foot held, joint limits and speed limits kept on every cycle, and failed agents compensated.
#include <jointly/core/episode.hpp>
#include <jointly/robots/robot.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

namespace jointly {
namespace {

using testing::hrp2;

// Every recorded cycle: inside the joint limits, within the speed limit of the previous cycle,
// the COM projection inside the support polygon.
void expect_valid_motion(const Episode& e, const std::vector<std::string>& failed = {}) {
  const Model& model = hrp2().robot.model;
  constexpr double period = 0.005;
  ASSERT_FALSE(e.trace.empty());
  for (std::size_t c = 0; c < e.trace.size(); ++c) {
    const CycleRecord& r = e.trace[c];
    ASSERT_GT(r.support_margin, 0.0) << "COM projection outside the support polygon at cycle " << c;
    for (int i = 0; i < model.size(); ++i) {
      const JointModel& j = model.joints[i];
      ASSERT_GE(r.q[i], j.lower) << j.name << " at cycle " << c;
      ASSERT_LE(r.q[i], j.upper) << j.name << " at cycle " << c;
      if (c > 0) {
        ASSERT_LE(std::abs(r.q[i] - e.trace[c - 1].q[i]), j.max_speed * period * (1 + 1e-9)) << j.name;
      }
    }
  }
  for (const std::string& name : failed) {
    const int i = model.joint_index(name);
    for (const CycleRecord& r : e.trace) ASSERT_EQ(r.q[i], hrp2().q0[i]) << name << " is failed and moved";
  }
  EXPECT_LT(e.max_foot_slip, 1e-3);
  EXPECT_LT(e.max_foot_tilt, 0.01);
}

TEST(Hrp2Reach, ThePapersFloorTarget) {
  const Episode e = hrp2().reach({0.25, -0.15, 0.05});
  EXPECT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " at " << e.final_distance << " m";
  EXPECT_LT(e.final_distance, 0.01);
  // The hand really went down to the floor: it started 0.6 m above the target. On the way the
  // left leg's limits shape the motion: a joint of it comes within the band where the leg asks
  // its hip carriers to turn it away (hold.hpp, ask_carriers).
  EXPECT_GT(e.trace.front().target_distance, 0.5);
  const Model& model = hrp2().robot.model;
  double nearest_limit = 1;
  for (const CycleRecord& r : e.trace)
    for (int i = 0; i < model.size(); ++i)
      if (model.joints[i].name.starts_with("LLEG"))
        nearest_limit = std::min({nearest_limit, r.q[i] - model.joints[i].lower, model.joints[i].upper - r.q[i]});
  EXPECT_LT(nearest_limit, kLegLimitBand);
  expect_valid_motion(e);
}

// A grid over the workspace in front of the right arm, from the floor to above the head.
std::vector<Vec3> workspace_targets() {
  std::vector<Vec3> targets;
  for (double x : {0.15, 0.3, 0.45})
    for (double y : {-0.45, -0.2, 0.05})
      for (double z : {0.05, 0.35, 0.7, 1.0}) targets.emplace_back(x, y, z);
  return targets;
}

class Hrp2Workspace : public ::testing::TestWithParam<Vec3> {};

TEST_P(Hrp2Workspace, ReachesWithoutFalling) {
  const Episode e = hrp2().reach(GetParam());
  EXPECT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " at " << e.final_distance << " m";
  expect_valid_motion(e);
}

INSTANTIATE_TEST_SUITE_P(Grid, Hrp2Workspace, ::testing::ValuesIn(workspace_targets()),
                         [](const ::testing::TestParamInfo<Vec3>& info) {
                           const Vec3& t = info.param;
                           auto cm = [](double v) { return (v < 0 ? "m" : "") + std::to_string(int(std::abs(v) * 100 + 0.5)); };
                           return "x" + cm(t.x()) + "_y" + cm(t.y()) + "_z" + cm(t.z());
                         });

TEST(Hrp2Reach, WorkspaceGridHasAtLeastTwentyTargets) { EXPECT_GE(workspace_targets().size(), 20u); }

TEST(Hrp2Failures, OneFailedElbowIsCompensated) {
  const std::vector<std::string> failed = {"RARM_JOINT3"};
  const Episode e = hrp2().reach({0.25, -0.15, 0.05}, failed);
  EXPECT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " at " << e.final_distance << " m";
  expect_valid_motion(e, failed);
}

TEST(Hrp2Failures, ThreeFailedAgentsAreCompensated) {
  const std::vector<std::string> failed = {"CHEST_JOINT0", "RARM_JOINT2", "RARM_JOINT4"};
  const Episode e = hrp2().reach({0.3, -0.3, 0.35}, failed);
  EXPECT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " at " << e.final_distance << " m";
  expect_valid_motion(e, failed);
}

TEST(Hrp2Failures, TooManyFailuresAreReportedNotHidden) {
  // With the whole right arm and the chest locked the hand cannot come down to the floor.
  const std::vector<std::string> failed = {"CHEST_JOINT0", "CHEST_JOINT1", "RARM_JOINT0", "RARM_JOINT1",
                                           "RARM_JOINT2",  "RARM_JOINT3",  "RARM_JOINT4", "RARM_JOINT5"};
  const Episode e = hrp2().reach({0.25, -0.15, 0.05}, failed);
  EXPECT_NE(e.outcome, Outcome::reached);
  EXPECT_GT(e.final_distance, 0.01);
  expect_valid_motion(e, failed);
}

}  // namespace
}  // namespace jointly
