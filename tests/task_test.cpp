// Tasks: curves sampled into waypoints (hand-computed cases), the path deviation metric, the
// episode runner's waypoint switching and stall detector, and the point task, which must run
// exactly the episode a point target always ran.
#include <jointly/core/episode.hpp>
#include <jointly/core/task.hpp>
#include <jointly/fitness/metrics.hpp>
#include <jointly/fitness/scenario.hpp>

#include "support/expect_points.hpp"
#include "support/hrp2_episodes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <numbers>

namespace jointly {
namespace {

using testing::expect_near;
using testing::hrp2;

TEST(CurveSampling, PiecesAreTheLengthOverTheSpacingRoundedUp) {
  EXPECT_EQ(sample_count(0.0, 0.1), 1u);
  EXPECT_EQ(sample_count(0.1, 0.02), 6u);
  EXPECT_EQ(sample_count(0.6, 0.2), 4u);  // 0.6 / 0.2 = 2.9999999999999996: three pieces
  EXPECT_EQ(sample_count(0.3, 0.1), 4u);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(sample_count(0.61, 0.2), 5u);
  EXPECT_EQ(sample_count(1.0, 0.3), 5u);
}

TEST(CurveSampling, AStraightLineIsCutIntoEqualPieces) {
  const std::vector<Vec3> s = sample_polyline({{0, 0, 0}, {1, 0, 0}}, 0.3);
  ASSERT_EQ(s.size(), 5u);  // ceil(1 / 0.3) = 4 pieces of 0.25
  for (int k = 0; k < 5; ++k) expect_near(s[k], {0.25 * k, 0, 0});
}

TEST(CurveSampling, APolylineIsWalkedByArcLengthAroundItsCorners) {
  // 0.3 along x, then 0.2 along y: 0.5 m in 5 pieces, the corner one of the samples.
  const std::vector<Vec3> s = sample_polyline({{0, 0, 0}, {0.3, 0, 0}, {0.3, 0.2, 0}}, 0.1);
  const std::vector<Vec3> expected = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}, {0.3, 0.1, 0}, {0.3, 0.2, 0}};
  ASSERT_EQ(s.size(), expected.size());
  for (std::size_t k = 0; k < s.size(); ++k) expect_near(s[k], expected[k]);
  // 0.25 m pieces over a corner at 0.3: the second sample is 0.05 past it.
  const std::vector<Vec3> coarse = sample_polyline({{0, 0, 0}, {0.3, 0, 0}, {0.3, 0.2, 0}}, 0.25);
  ASSERT_EQ(coarse.size(), 3u);
  expect_near(coarse[1], {0.25, 0, 0});
  const std::vector<Vec3> past = sample_polyline({{0, 0, 0}, {0.3, 0, 0}, {0.3, 0.3, 0}}, 0.2);  // 0.6 m, 3 pieces
  ASSERT_EQ(past.size(), 4u);
  expect_near(past[2], {0.3, 0.1, 0});
}

TEST(CurveSampling, RepeatedPointsAndSinglePointsAreHarmless) {
  const std::vector<Vec3> s = sample_polyline({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, 0.5);
  ASSERT_EQ(s.size(), 3u);
  expect_near(s[1], {0.5, 0, 0});
  const std::vector<Vec3> one = sample_polyline({{1, 2, 3}}, 0.1);
  ASSERT_EQ(one.size(), 1u);
  expect_near(one[0], {1, 2, 3});
  EXPECT_THROW(sample_polyline({}, 0.1), std::invalid_argument);
}

TEST(CurveSampling, ACircleFacingForwardStartsAtItsTopAndTurnsTowardsMinusY) {
  const Vec3 centre(1, 2, 3), normal(2, 0, 0);  // not unit: only its direction counts
  const double r = 0.5;
  const std::vector<Vec3> s = sample_circle(centre, normal, r, 0.1);
  const std::size_t pieces = 32;  // ceil(2 pi 0.5 / 0.1) = ceil(31.4)
  ASSERT_EQ(s.size(), pieces + 1);
  expect_near(s.front(), {1, 2, 3.5});
  expect_near(s.back(), s.front());
  const double a = 2 * std::numbers::pi / pieces;
  expect_near(s[1], {1, 2 - r * std::sin(a), 3 + r * std::cos(a)});
  expect_near(s[pieces / 4], {1, 1.5, 3});  // a quarter turn: the -y side
  const double chord = 2 * r * std::sin(a / 2);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR((s[k] - centre).norm(), r, 1e-12) << k;
    EXPECT_NEAR((s[k] - centre).x(), 0.0, 1e-12) << k << " is off the circle's plane";
    if (k > 0) {
      EXPECT_NEAR((s[k] - s[k - 1]).norm(), chord, 1e-12) << k;
    }
  }
  EXPECT_LE(chord, 0.1);
}

TEST(CurveSampling, AHorizontalCircleStartsInFrontAndTurnsTowardsPlusY) {
  const std::vector<Vec3> s = sample_circle({0, 0, 1}, {0, 0, 1}, 0.1, 0.05);
  ASSERT_EQ(s.size(), 14u);  // ceil(0.628 / 0.05) = 13 pieces
  expect_near(s[0], {0.1, 0, 1});
  EXPECT_GT(s[1].y(), 0);
  for (const Vec3& p : s) EXPECT_NEAR(p.z(), 1.0, 1e-15);
}

TEST(CurveSampling, ATiltedCircleStaysInItsPlane) {
  const Vec3 centre(0.3, -0.2, 0.7), n = Vec3(1, -1, 1).normalized();
  const std::vector<Vec3> s = sample_circle(centre, {1, -1, 1}, 0.08, 0.01);
  for (const Vec3& p : s) {
    EXPECT_NEAR((p - centre).dot(n), 0.0, 1e-14);
    EXPECT_NEAR((p - centre).norm(), 0.08, 1e-14);
  }
  // Its top: the highest sample is the first.
  for (const Vec3& p : s) EXPECT_LE(p.z(), s.front().z() + 1e-15);
  EXPECT_THROW(sample_circle(centre, Vec3::Zero(), 0.1, 0.01), std::invalid_argument);
}

TEST(PathDeviation, IsTheDistanceToTheNearestSegmentOfThePathFromTheStart) {
  PathDeviation d({{1, 0, 0}, {1, 1, 0}});
  d.observe({0, 0, 0});      // the start: on the path
  d.observe({0.5, 0.1, 0});  // 0.1 off the first segment
  d.observe({1.2, 0.5, 0});  // 0.2 off the second
  d.observe({2, 2, 0});      // beyond the end: sqrt 2 from (1, 1, 0)
  EXPECT_NEAR(d.max(), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(d.mean(), (0 + 0.1 + 0.2 + std::sqrt(2.0)) / 4, 1e-15);
  EXPECT_NEAR(segment_distance({0, 3, 0}, {0, 0, 0}, {0, 0, 0}), 3.0, 1e-15);
}

// The episode loop before tasks existed, verbatim: what a point task must reproduce bit for bit.
Episode reference_point_episode(const Controller& controller, const Vec3& target, const EpisodeOptions& options) {
  const Model& model = hrp2().robot.model;
  Episode e;
  CycleState state = make_cycle_state(model, hrp2().q0);
  const SharedState& shared = state.agents.shared;
  double at_checkpoint = std::numeric_limits<double>::infinity();
  for (e.cycles = 0;; ++e.cycles) {
    sense(model, controller, target, state);
    e.trace.push_back({.q = state.kinematics.q, .hand = shared.hand, .com = shared.com, .gamma = shared.support.gamma,
                       .target_distance = shared.target_distance, .com_distance = shared.com_distance,
                       .support_margin = shared.support.edge_distance});
    e.final_distance = shared.target_distance;
    if (shared.support.edge_distance < 0) return e.outcome = Outcome::fell, e;
    if (shared.target_distance < options.tolerance) return e.outcome = Outcome::reached, e;
    if (e.cycles >= options.max_cycles) return e.outcome = Outcome::cycle_limit, e;
    if (e.cycles % options.stall_cycles == 0) {
      if (at_checkpoint - shared.target_distance < options.stall_progress && e.cycles > 0) return e.outcome = Outcome::stalled, e;
      at_checkpoint = shared.target_distance;
    }
    step(model, controller, state);
  }
}

TEST(PointTask, RunsBitForBitTheEpisodeOfAPointTarget) {
  const Robot& robot = hrp2().robot;
  const std::vector<std::vector<std::string>> failures = {{}, {"RARM_JOINT3"}, {"RARM_JOINT0", "RARM_JOINT1", "RARM_JOINT2", "RARM_JOINT3"}};
  for (const Vec3& target : {Vec3(0.25, -0.15, 0.05), Vec3(0.3, -0.3, 0.8), Vec3(0.6, -0.3, 1.3)}) {
    for (const auto& failed : failures) {
      Controller c = stance_controller(robot, hrp2().q0, robot.default_gains, joint_indices(robot, failed, "test"));
      c.stall_detours.clear();  // the old loop ended at a stall (tests/stall_detour_test.cpp has what follows one now)
      EpisodeOptions options;
      options.record = true;
      options.max_cycles = 1500;
      Task task = point_task(target);
      task.switch_radius = 0.5;  // a point task has nothing to switch to, whatever its radius
      const Episode e = run_episode(robot.model, c, hrp2().q0, task, options);
      const Episode old = reference_point_episode(c, target, options);
      ASSERT_EQ(e.outcome, old.outcome);
      ASSERT_EQ(e.cycles, old.cycles);
      EXPECT_EQ(e.final_distance, old.final_distance);
      EXPECT_EQ(e.waypoints_passed, e.outcome == Outcome::reached ? 1 : 0);
      ASSERT_EQ(e.trace.size(), old.trace.size());
      for (std::size_t k = 0; k < e.trace.size(); ++k) {
        ASSERT_EQ(e.trace[k].q, old.trace[k].q) << "cycle " << k;
        ASSERT_EQ(e.trace[k].waypoint, 0);
      }
    }
  }
}

TEST(TaskEpisode, TheStallDetectorWatchesTheDistanceStillToGoNotTheActiveWaypoint) {
  // Waypoints 1 cm apart down a line, watched every 10 cycles: the distance to the active
  // waypoint stays about a switching radius, so it does not shrink by 1 mm between checks,
  // while the distance still to go does.
  Task task;
  task.waypoints = sample_polyline({{0.3, -0.3, 0.9}, {0.3, -0.3, 0.5}}, 0.01);
  task.switch_radius = 0.015;
  EpisodeOptions options;
  options.record = true;
  options.stall_cycles = 10;
  // The paper's support leg and turns: the profile's leg waits for a stall longer than these
  // 10-cycle windows, and a joint may hold its turn for 80 cycles.
  const auto& h = testing::hrp2_paper_leg();
  Controller c = stance_controller(h.robot, h.q0, h.robot.default_gains);
  c.turn_demand = 0;
  const Episode e = run_episode(h.robot.model, c, h.q0, task, options);
  ASSERT_EQ(e.outcome, Outcome::reached) << outcome_name(e.outcome) << " after " << e.cycles << " cycles";
  bool active_distance_would_stall = false;
  for (std::size_t k = 20; k < e.trace.size(); k += 10)
    active_distance_would_stall |= e.trace[k - 10].target_distance - e.trace[k].target_distance < options.stall_progress;
  EXPECT_TRUE(active_distance_would_stall) << "the case does not exercise the detector";
}

// Where along `w` the point p lies (it must lie on the polyline, to 1e-12 m): its arc length.
double arc_of_point_on(const std::vector<Vec3>& w, const Vec3& p) {
  double arc = 0;
  for (std::size_t k = 1; k < w.size(); ++k) {
    const Vec3 piece = w[k] - w[k - 1];
    const double t = std::clamp((p - w[k - 1]).dot(piece) / piece.squaredNorm(), 0.0, 1.0);
    if ((w[k - 1] + t * piece - p).norm() < 1e-12) return arc + t * piece.norm();
    arc += piece.norm();
  }
  ADD_FAILURE() << "not on the path: " << p.transpose();
  return arc;
}

// The attractor the agents read (the shared target) on every cycle of a path, with the active
// waypoint of the same cycle.
std::vector<std::pair<Vec3, int>> attractors(const Task& task) {
  std::vector<Vec3> seen;
  const Episode e = hrp2().reach(task, {}, [&seen](const CycleState& s) { seen.push_back(s.agents.shared.target); });
  EXPECT_EQ(e.outcome, Outcome::reached);
  std::vector<std::pair<Vec3, int>> out;
  for (std::size_t c = 0; c < e.trace.size(); ++c) out.emplace_back(seen[c], e.trace[c].waypoint);
  return out;
}

TEST(TaskEpisode, TheAttractorGlidesAlongThePathNeverMoreThanTheLeadBeyondTheActiveWaypoint) {
  Task task;
  task.waypoints = sample_polyline({{0.3, -0.3, 0.8}, {0.3, -0.1, 0.8}, {0.3, -0.1, 1.0}}, 0.03);
  std::vector<double> at{0};
  for (std::size_t k = 1; k < task.waypoints.size(); ++k) at.push_back(at.back() + (task.waypoints[k] - task.waypoints[k - 1]).norm());
  int between = 0;
  for (const auto& [attractor, active] : attractors(task)) {
    if (active == 0) {
      ASSERT_EQ(attractor, task.waypoints[0]);  // the hand is not on the path yet
      continue;
    }
    const double arc = arc_of_point_on(task.waypoints, attractor);
    ASSERT_LE(arc, at[active] + task.lead * task.switch_radius + 1e-12) << "waypoint " << active;
    between += (attractor - task.waypoints[active]).norm() > 1e-6;
  }
  EXPECT_GT(between, 20);  // it glides: most cycles' attractor is no waypoint
  // The paper's attractor: the active waypoint itself, on every cycle.
  task.lead = 0;
  for (const auto& [attractor, active] : attractors(task)) ASSERT_EQ(attractor, task.waypoints[active]);
}

// A path up and sharply back down: on the way back the hand's nearest point is on the way back,
// so the attractor keeps `lead` ahead of the hand. Had the way up been taken for its nearest
// segment (the point on the way back projects inside it), the attractor would sit on the hand
// itself a little past the turn, and the hand would stall there (it did, 10 of 15 waypoints in).
TEST(TaskEpisode, APathThatTurnsBackOnItselfIsFollowedPastTheTurn) {
  Task task;
  task.waypoints = sample_polyline({{0.261, -0.314, 0.705}, {0.291, -0.242, 0.935}, {0.222, -0.272, 0.783}}, 0.03);
  std::vector<double> at{0};
  for (std::size_t k = 1; k < task.waypoints.size(); ++k) at.push_back(at.back() + (task.waypoints[k] - task.waypoints[k - 1]).norm());
  const auto seen = attractors(task);  // expects the target reached
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().second, static_cast<int>(task.waypoints.size()) - 1);
  for (const auto& [attractor, active] : seen) {
    if (active == 0) continue;
    ASSERT_LE(arc_of_point_on(task.waypoints, attractor), at[active] + task.lead * task.switch_radius + 1e-12);
  }
}

TEST(TaskEpisode, FinalDistanceIsThePathStillToGo) {
  // Stopped early, the hand is short of the second waypoint: what remains is the distance to it
  // plus the rest of the path.
  Task task;
  task.waypoints = {{0.3, -0.3, 0.8}, {0.3, -0.1, 0.8}, {0.3, -0.1, 1.0}};
  EpisodeOptions options;
  options.record = true;
  options.max_cycles = 5;
  const Episode e = hrp2().run(task, options);
  ASSERT_EQ(e.outcome, Outcome::cycle_limit);
  const CycleRecord& last = e.trace.back();
  double rest = 0;
  for (std::size_t k = last.waypoint; k + 1 < task.waypoints.size(); ++k) rest += (task.waypoints[k + 1] - task.waypoints[k]).norm();
  EXPECT_NEAR(e.final_distance, (last.hand - task.waypoints[last.waypoint]).norm() + rest, 1e-12);
  EXPECT_EQ(e.waypoints_passed, last.waypoint);
}

TEST(TaskEpisode, AnEmptyTaskIsRefused) {
  const Robot& robot = hrp2().robot;
  const Controller c = stance_controller(robot, hrp2().q0, robot.default_gains, {});
  EXPECT_THROW(run_episode(robot.model, c, hrp2().q0, Task{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace jointly
