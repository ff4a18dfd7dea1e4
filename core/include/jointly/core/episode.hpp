// The episode runner: cycle from a start posture until the hand has passed the task's waypoints
// and is at its target, the robot falls, the agents stall, or the cycle limit is hit.
#pragma once

#include <jointly/core/controller.hpp>
#include <jointly/core/task.hpp>

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

namespace jointly {

enum class Outcome { reached, fell, stalled, cycle_limit, collided };

std::string_view outcome_name(Outcome outcome);

struct EpisodeOptions {
  int max_cycles = 4000;
  double tolerance = 0.01;       // m: reached when eps_target is below it
  int stall_cycles = 200;        // stalled when the distance still to go improved by less than
  double stall_progress = 1e-3;  // this many metres over the last stall_cycles cycles
  bool record = false;           // keep the per-cycle trace
};

// A hand that closes on its target by less than this part of the distance in a stall window (at
// that pace it would need more than 20 windows) takes a detour while one is left; on a detour, it
// turns back to the target.
inline constexpr double kDetourPace = 0.05;

// The state at the start of a cycle, before the agents step.
struct CycleRecord {
  Eigen::VectorXd q;
  Vec3 hand;
  Vec3 com;
  double gamma = 1;
  double target_distance = 0;
  double com_distance = 0;
  double support_margin = 0;  // D1
  int waypoint = 0;           // the active waypoint: the task's first not yet passed
  int detour = 0;             // the stall detour the hand is sent to instead (1: the first, or the retreat), 0: none
  double hand_speed = 0;      // m/s, over the step before this cycle
  // Under speed control: the desired speed for this cycle's step and the coefficients it is
  // taken with (K_s,i; in central mode all equal K_s). Empty without speed control.
  double desired_speed = 0;
  Eigen::VectorXd speed_gain{};
  // The smallest clearance (m) to an obstacle and between the robot's own bodies; infinity where
  // there is nothing to measure.
  double clearance_obstacles = 0;
  double clearance_self = 0;
};

struct Episode {
  Outcome outcome = Outcome::cycle_limit;
  int cycles = 0;                 // steps taken
  // m, the distance still to go at the end: from the hand to the active waypoint, then along the
  // remaining waypoints to the target (for a point target, the distance to it). It never grows
  // when a waypoint is passed (triangle inequality), so the stall detector watches it too.
  double final_distance = 0;
  int waypoints_passed = 0;       // the last one counts when the target is reached
  double max_foot_slip = 0;       // m, largest distance of a held foot from where it stood
  double max_foot_tilt = 0;       // rad, the same for its orientation
  double min_support_margin = 0;  // m, smallest D1 seen (0 without a support polygon)
  int vetoed_cycles = 0;          // cycles in which a held leg could not follow the whole step
  int speed_saturated_cycles = 0; // under speed control: cycles in which the desired speed was out of reach
  int detours = 0;                // stall detours taken (Controller::stall_detours), or the retreat
  // m, the smallest clearance seen to an obstacle and between the robot's own bodies (infinity:
  // nothing measured). Below 0 the episode ends as collided, a failure like fell.
  double min_clearance_obstacles = std::numeric_limits<double>::infinity();
  double min_clearance_self = std::numeric_limits<double>::infinity();
  // The path segments the attractor's search measured (the work of following the path, for
  // tests: a few per cycle, however many waypoints the task has).
  long long path_segments_measured = 0;
  std::vector<CycleRecord> trace;
};

// Called once per cycle with the state the agents have just sensed (before they step), and once
// more for the final state: what measures a motion (fitness/metrics.hpp) looks at.
using CycleObserver = std::function<void(const CycleState&)>;

// The agents are attracted by the task's first waypoint not yet passed, the one CycleState's
// shared target holds, or by a detour from the target: when the hand stalls short of the task's
// last waypoint (or closes on it slower than kDetourPace), it is sent to the target plus the
// controller's next stall detour until it passes within the switching radius of that point or
// closes on it slower than kDetourPace (a detour is there to leave the stall's posture, not to
// reach its point: crawling on, it spent what was left of the episode), and then back to the
// target. A stall with no detour left, or short of an earlier waypoint (a detour would leave the
// path the task asks for), ends the episode; a task with obstacles or a speed profile takes none
// (there a slow hand is slowed on purpose, and a detour could take it round the wrong side of an
// obstacle). Instead, a task with obstacles and no speed profile that stalls short of its last
// waypoint retreats, once: the hand is sent back to where it started, as to a detour, and then to
// the target again, by then with the support leg pulling too (controller.hpp,
// kCarrierStallSpeed). A hand that came down on a table top above its target (the arm alone
// reaches no lower) so comes back and goes under it; Episode::detours counts the retreat. The
// agents see only another shared target,
// as when a waypoint is passed: none of them reads more. The agents keep clear of the task's
// obstacles (and of their own bodies where the controller has self-collision pairs), at the
// task's speed profile (a minimum-jerk profile spreads the path from the start hand through the
// waypoints over its duration); the observer sees the state once the cycle's switch is made.
Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Task& task, const EpisodeOptions& options = {},
                    const CycleObserver& observe = nullptr);
// The point target: run_episode(point_task(target)), no speed control.
Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Vec3& target, const EpisodeOptions& options = {},
                    const CycleObserver& observe = nullptr);

}  // namespace jointly
