// Stall detours (episode.hpp, Controller::stall_detours): the hand is sent to a detour only where
// the stall detector's window saw it close on its target by less than max(1 mm, kDetourPace of the
// distance), each detour at most once and in the profile's order, until the hand is within the
// switching radius of its point or a window closes on that point as slowly; while it is sent there
// the agents' shared target is the target plus that offset, and otherwise the target. Trials of
// `jointly tolerance` (seed 1, oracle-certified targets) that stalled without detours are reached
// with them, on a held foot inside the polygon and with the locked joints still; a task with an
// obstacle takes none, nor does a stall short of a task's first waypoint.
#include <jointly/core/collision.hpp>
#include <jointly/robots/builtin.hpp>

#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace jointly {
namespace {

const std::vector<Vec3>& profile_detours() { return testing::hrp2().robot.stall_detours; }

// The trials below stalled under the paper's support leg; with the profile's waiting one the two
// that need a detour are reached without, and the crawling one runs to the cycle limit.
Episode detour_episode(const Vec3& target, const std::vector<std::string>& failed, bool with_detours) {
  const testing::Hrp2Stance& hrp2 = testing::hrp2_paper_leg();
  Controller c = stance_controller(hrp2.robot, hrp2.q0, hrp2.robot.default_gains, joint_indices(hrp2.robot, failed, "test"));
  if (!with_detours) c.stall_detours.clear();
  EpisodeOptions options;
  options.record = true;
  return run_episode(hrp2.robot.model, c, hrp2.q0, point_task(target), options);
}

// Where the agents were attracted in a recorded cycle, from the record's detour alone.
Vec3 expected_attractor(const Vec3& target, const CycleRecord& r) {
  return r.detour == 0 ? target : Vec3(target + profile_detours()[r.detour - 1]);
}

// Whether a window that closed on its attractor by `progress`, ending `distance` from it, is one the
// rule answers (a detour taken, or one ended): less than max(1 mm, kDetourPace of the distance).
bool window_is_slow(double progress, double distance, const EpisodeOptions& options) {
  return progress < std::max(options.stall_progress, kDetourPace * distance);
}

// Before the first detour every window is 200 cycles long from cycle 0; the detour starts after
// the first window that closed on the target too slowly, and no earlier.
void expect_first_detour_where_the_window_was_slow(const Episode& e, const EpisodeOptions& options) {
  const auto first = std::find_if(e.trace.begin(), e.trace.end(), [](const CycleRecord& r) { return r.detour > 0; });
  ASSERT_NE(first, e.trace.end());
  const auto switched_at = static_cast<int>(first - e.trace.begin()) - 1;  // the record before the switch
  ASSERT_EQ(switched_at % options.stall_cycles, 0);
  for (int c = options.stall_cycles; c <= switched_at; c += options.stall_cycles) {
    const double distance = e.trace[c].target_distance;
    const double progress = e.trace[c - options.stall_cycles].target_distance - distance;
    EXPECT_EQ(window_is_slow(progress, distance, options), c == switched_at) << "window ending at cycle " << c;
  }
  EXPECT_EQ(first->detour, 1);
}

// Every detour ends where the rule says: at the first cycle that finds the hand within the switching
// radius of its point, or at the end of the first of its 200-cycle windows that closed on that point
// by less than max(1 mm, kDetourPace of the distance), and no earlier. Returns how many ended at a
// window that still closed on it by a millimetre or more: crawls, which a detour ended only by a
// stall would have gone on with.
int expect_detours_end_where_the_rule_says(const Episode& e, const Vec3& target, const EpisodeOptions& options,
                                           double switch_radius) {
  int crawls_ended = 0;
  const auto size = static_cast<int>(e.trace.size());
  for (int first = 1; first < size; ++first) {
    const int detour = e.trace[first].detour;
    if (detour == 0 || e.trace[first - 1].detour == detour) continue;
    int last = first;
    while (last + 1 < size && e.trace[last + 1].detour == detour) ++last;
    const Vec3 point = target + profile_detours()[detour - 1];
    const auto distance = [&](int c) { return (e.trace[c].hand - point).norm(); };
    const std::string what = "detour " + std::to_string(detour) + " from cycle " + std::to_string(first);
    for (int c = first; c <= last; ++c) EXPECT_GE(distance(c), switch_radius) << what << ", cycle " << c;
    bool ended_by_window = false;
    for (int end = first - 1 + options.stall_cycles; end <= last; end += options.stall_cycles) {
      const double progress = distance(end - options.stall_cycles) - distance(end);
      const bool slow = window_is_slow(progress, distance(end), options);
      EXPECT_EQ(slow, end == last) << what << ", window ending at cycle " << end;
      ended_by_window = slow;
      crawls_ended += slow && progress >= options.stall_progress;
    }
    if (last + 1 < size) {
      EXPECT_TRUE(ended_by_window || distance(last + 1) < switch_radius) << what;
    }
    first = last;
  }
  return crawls_ended;
}

// The built-in profile's offsets, read back in their order: the first one is the test's.
TEST(StallDetour, TheProfileGivesThemInOrder) {
  const nlohmann::json listed = nlohmann::json::parse(builtin_hrp2_profile())["stall_detours"];
  ASSERT_FALSE(listed.empty());
  ASSERT_EQ(profile_detours().size(), listed.size());
  for (std::size_t k = 0; k < listed.size(); ++k)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(profile_detours()[k][a], listed[k][a].get<double>()) << "detour " << k;
}

TEST(StallDetour, StalledTrialsAreReachedThroughDetours) {
  struct Trial {
    Vec3 target;
    std::vector<std::string> failed;
  };
  const Trial trials[] = {
      {{0.3162262274, -0.1764557753, 0.2573570892}, {"RLEG_JOINT2", "RARM_JOINT4"}},
      {{0.2923123049, -0.1627051161, 0.3183815703}, {"RLEG_JOINT2", "LARM_JOINT3", "LARM_JOINT6"}},
  };
  const testing::Hrp2Stance& hrp2 = testing::hrp2_paper_leg();
  for (const Trial& t : trials) {
    const std::string what = std::to_string(t.failed.size()) + " locked";
    const Episode without = detour_episode(t.target, t.failed, false);
    EXPECT_EQ(without.outcome, Outcome::stalled) << what;  // not vacuous: a detour is needed
    const Episode e = detour_episode(t.target, t.failed, true);
    EXPECT_EQ(e.outcome, Outcome::reached) << what;
    EXPECT_GE(e.detours, 1) << what;
    expect_first_detour_where_the_window_was_slow(e, EpisodeOptions{});
    expect_detours_end_where_the_rule_says(e, t.target, EpisodeOptions{}, point_task(t.target).switch_radius);
    int last_detour = 0;
    for (std::size_t k = 0; k < e.trace.size(); ++k) {
      const CycleRecord& r = e.trace[k];
      ASSERT_NEAR(r.target_distance, (r.hand - expected_attractor(t.target, r)).norm(), 1e-12) << what << ", cycle " << k;
      if (r.detour > 0) {
        ASSERT_TRUE(r.detour == last_detour || r.detour == last_detour + 1) << what << ", cycle " << k;
        last_detour = r.detour;
      }
      for (const std::string& name : t.failed)
        ASSERT_NEAR(r.q[hrp2.joint(name)], hrp2.q0[hrp2.joint(name)], 1e-12) << what << ", " << name << ", cycle " << k;
    }
    EXPECT_EQ(last_detour, e.detours) << what;
    EXPECT_GT(e.min_support_margin, 0.0) << what;
    EXPECT_LT(e.max_foot_slip, 1e-3) << what;
    EXPECT_LT(e.max_foot_tilt, 0.01) << what;
  }
}

// A tolerance trial (seed 1, k = 3) whose second detour closes on its point by 8 mm in its second
// window, under 5 % of the 19 cm still to go: it ends there, and the third detour follows, where a
// detour ended only by a stall crawled on towards its point until the cycle limit.
TEST(StallDetour, ADetourThatCrawlsEnds) {
  const Vec3 target(0.17849934381290325, -0.035440252172594278, 0.16406653276808003);
  const Episode e = detour_episode(target, {"RLEG_JOINT3", "RLEG_JOINT2", "LARM_JOINT0"}, true);
  EXPECT_NE(e.outcome, Outcome::cycle_limit);
  EXPECT_EQ(e.detours, static_cast<int>(profile_detours().size()));
  EXPECT_GE(expect_detours_end_where_the_rule_says(e, target, EpisodeOptions{}, point_task(target).switch_radius), 1);
}

TEST(StallDetour, NoneWhereTheHandClosesOnItsTarget) {
  const Episode e = detour_episode(Vec3(0.25, -0.15, 0.05), {}, true);
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_EQ(e.detours, 0);
}

// The bar in front of the chest (the obstacle training scenario): the hand slides round it slower
// than kDetourPace, which with detours allowed sent it round the wrong side until the cycle limit.
TEST(StallDetour, NoneInATaskWithObstacles) {
  Task task = point_task(Vec3(0.35, -0.2, 0.8));
  task.obstacles.push_back(capsule(Vec3(0.22, -0.6, 0.74), Vec3(0.22, 0.0, 0.74), 0.02));
  const Episode e = testing::hrp2().reach(task);
  EXPECT_EQ(e.outcome, Outcome::reached);
  EXPECT_EQ(e.detours, 0);
  for (const CycleRecord& r : e.trace) ASSERT_EQ(r.detour, 0);
}

// A first waypoint out of reach, 1.5 m in front: the hand stalls short of it, and a detour there
// would leave the path the task asks for.
TEST(StallDetour, NoneShortOfAnEarlierWaypoint) {
  Task task;
  task.waypoints = {Vec3(1.5, -0.2, 0.8), Vec3(0.3, -0.3, 0.8)};
  const Episode e = testing::hrp2().reach(task);
  EXPECT_EQ(e.outcome, Outcome::stalled);
  EXPECT_EQ(e.waypoints_passed, 0);
  EXPECT_EQ(e.detours, 0);
}

}  // namespace
}  // namespace jointly
