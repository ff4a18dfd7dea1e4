// HRP-2 follows trajectories (paper, section 5.2): sampled lines, circles and a path down to the
// floor, its waypoints passed in order, each within its switching radius, without falling and
// with the left foot held on every cycle.
#include <jointly/core/episode.hpp>
#include <jointly/core/task.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/runs/run_config.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

namespace jointly {
namespace {

using testing::hrp2;

struct Trajectory {
  std::string name;
  Task task;
};

Task line(const std::vector<Vec3>& corners, double spacing = 0.03) {
  Task t;
  t.waypoints = sample_polyline(corners, spacing);
  return t;
}

Task circle(const Vec3& centre, const Vec3& normal, double radius, double spacing = 0.03) {
  Task t;
  t.waypoints = sample_circle(centre, normal, radius, spacing);
  return t;
}

// Over the right arm's workspace, from the floor to above the shoulder.
std::vector<Trajectory> trajectories() {
  return {
      {"forward_at_chest", line({{0.2, -0.3, 0.9}, {0.4, -0.3, 0.9}})},
      {"across_the_body", line({{0.3, -0.4, 0.8}, {0.3, 0.0, 0.8}})},
      {"down_in_front", line({{0.3, -0.2, 1.0}, {0.3, -0.2, 0.6}})},
      {"diagonal", line({{0.2, -0.4, 0.6}, {0.4, -0.1, 1.0}})},
      {"square_in_front", line({{0.3, -0.3, 0.8}, {0.3, -0.1, 0.8}, {0.3, -0.1, 1.0}, {0.3, -0.3, 1.0}, {0.3, -0.3, 0.8}})},
      {"zigzag", line({{0.25, -0.4, 0.7}, {0.35, -0.3, 0.8}, {0.25, -0.2, 0.9}, {0.35, -0.1, 1.0}})},
      {"down_to_the_floor", line({{0.2, -0.3, 0.7}, {0.25, -0.2, 0.4}, {0.25, -0.15, 0.05}}, 0.05)},
      {"circle_in_front_of_the_chest", circle({0.3, -0.2, 0.9}, Vec3::UnitX(), 0.1)},
      {"horizontal_circle", circle({0.3, -0.25, 0.8}, Vec3::UnitZ(), 0.08)},
      {"tilted_circle", circle({0.3, -0.2, 0.7}, {1, -1, 1}, 0.08)},
      {"small_circle_low", circle({0.3, -0.25, 0.4}, Vec3::UnitX(), 0.05, 0.02)},
  };
}

class Hrp2Trajectory : public ::testing::TestWithParam<Trajectory> {};

TEST_P(Hrp2Trajectory, PassesEveryWaypointInOrderWithoutFalling) {
  const Task& task = GetParam().task;
  const Episode e = hrp2().reach(task);
  ASSERT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " with " << e.final_distance << " m to go, "
                                         << e.waypoints_passed << " of " << task.waypoints.size() << " waypoints passed";
  EXPECT_EQ(e.waypoints_passed, static_cast<int>(task.waypoints.size()));
  // From the recorded hand alone: the active waypoint never goes back, and a cycle that moves on
  // from waypoint k has the hand within the switching radius of k (and of every one it skips).
  int active = 0;
  for (std::size_t c = 0; c < e.trace.size(); ++c) {
    const CycleRecord& r = e.trace[c];
    ASSERT_GE(r.waypoint, active) << "cycle " << c;
    for (int k = active; k < r.waypoint; ++k)
      ASSERT_LT((r.hand - task.waypoints[k]).norm(), task.switch_radius) << "waypoint " << k << " passed at cycle " << c;
    active = r.waypoint;
    ASSERT_GT(r.support_margin, 0.0) << "COM projection outside the support polygon at cycle " << c;
  }
  EXPECT_EQ(active, static_cast<int>(task.waypoints.size()) - 1);
  EXPECT_LT((e.trace.back().hand - task.target()).norm(), EpisodeOptions{}.tolerance);
  EXPECT_LT(e.max_foot_slip, 1e-3);
  EXPECT_LT(e.max_foot_tilt, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Workspace, Hrp2Trajectory, ::testing::ValuesIn(trajectories()),
                         [](const ::testing::TestParamInfo<Trajectory>& info) { return info.param.name; });

TEST(Hrp2Trajectory, AtLeastTenTrajectoriesOfSeveralWaypoints) {
  EXPECT_GE(trajectories().size(), 10u);
  for (const Trajectory& t : trajectories()) EXPECT_GE(t.task.waypoints.size(), 3u) << t.name;
}

// The trajectory preset trains on tasks that its held-out scenario does not share, and the default
// gains follow every one of both to its end, so the deviation fitness starts from a reached score.
TEST(Hrp2Trajectory, ThePresetsScenariosAreTrajectoriesTheDefaultsFollow) {
  const RunConfig config = read_run_config(JOINTLY_CONFIGS "/trajectory.json");
  EXPECT_EQ(config.fitness, FitnessKind::deviation);
  const Scenario heldout = load_scenario(JOINTLY_CONFIGS "/scenarios/hrp2_trajectory_heldout.json");
  for (const Scenario* s : {&config.scenario, &heldout}) {
    EXPECT_TRUE(s->targets.empty()) << s->name;
    ASSERT_GE(s->tasks.size(), 5u) << s->name;
    for (const Task& t : s->tasks) EXPECT_GT(t.waypoints.size(), 10u) << s->name;
    const Evaluation e = Evaluator(hrp2().robot, *s, FitnessKind::deviation).evaluate(hrp2().robot.default_gains);
    EXPECT_EQ(e.reached, e.episodes) << s->name;
    EXPECT_LT(e.fitness, 0.05) << s->name;  // a mean deviation in m
  }
  for (const Task& trained : config.scenario.tasks)
    for (const Task& judged : heldout.tasks) EXPECT_NE(trained.waypoints, judged.waypoints);
}

}  // namespace
}  // namespace jointly
