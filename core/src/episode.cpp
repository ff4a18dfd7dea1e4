#include <jointly/core/episode.hpp>

#include <jointly/core/segment_boxes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace jointly {

std::string_view outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::reached: return "reached";
    case Outcome::fell: return "fell";
    case Outcome::stalled: return "stalled";
    case Outcome::cycle_limit: return "cycle_limit";
    case Outcome::collided: return "collided";
  }
  return "unknown";
}

namespace {

CycleRecord record_of(const CycleState& s, std::size_t waypoint, int detour) {
  const SharedState& sh = s.agents.shared;
  const SpeedData& sp = s.speed;
  return {s.kinematics.q, sh.hand, sh.com, sh.balance ? sh.support.gamma : 1.0, sh.target_distance,
          sh.com_distance, sh.support.edge_distance, static_cast<int>(waypoint), detour, sh.hand_velocity.norm(),
          sp.active ? sp.desired : 0.0, sp.active ? sp.gain : Eigen::VectorXd(), s.clearance.min_obstacle,
          s.clearance.min_self};
}

// beyond[k]: the length of the path from waypoint k through the later ones to the target.
std::vector<double> lengths_beyond(const std::vector<Vec3>& waypoints) {
  std::vector<double> beyond(waypoints.size(), 0.0);
  for (std::size_t k = waypoints.size() - 1; k-- > 0;) beyond[k] = beyond[k + 1] + (waypoints[k + 1] - waypoints[k]).norm();
  return beyond;
}

// The first waypoint from `active` on that the hand is not within the switching radius of; the
// target is never passed this way (it waits for the episode's tolerance).
std::size_t first_not_passed(const Task& task, std::size_t active, const Vec3& hand) {
  while (active + 1 < task.waypoints.size() && (hand - task.waypoints[active]).norm() < task.switch_radius) ++active;
  return active;
}

// Following the path: where along the waypoint polyline the hand is, and the point `lead`
// further on that the agents are attracted by. The hand's nearest point is sought on the segments
// from the one it was last on to the one ending at the active waypoint, walking forward only; the
// attractor never goes more than `lead` beyond the active waypoint, so a hand that falls behind it
// still closes on it. The nearest of those segments, not the first one the hand projects inside:
// where the path turns back on itself, a point on the way back also projects inside the way out,
// `lead` short of itself, and the hand held still on such a point (its own attractor). Of
// segments equally near, the first. The segments are sought through their boxes
// (segment_boxes.hpp), and the attractor's segment by bisection of the arc lengths, so that a
// cycle's work does not grow with the waypoints within the switching radius or passed.
struct PathFollower {
  std::vector<double> at;   // at[k]: the arc length from waypoint 0 to waypoint k
  SegmentBoxes boxes;       // of the waypoints' segments
  std::size_t segment = 1;  // the segment waypoint[segment - 1] -> waypoint[segment] the hand is on
  long long measured = 0;   // segments measured (Episode::path_segments_measured)

  double position(const std::vector<Vec3>& w, const Vec3& hand, std::size_t active) {
    double nearest = std::numeric_limits<double>::infinity(), arc = 0;
    std::size_t found = segment;
    const auto measure = [&](int index) {
      ++measured;
      const auto k = static_cast<std::size_t>(index);
      const Vec3 piece = w[k] - w[k - 1];
      const double length = at[k] - at[k - 1];
      const double along = length > 0 ? std::clamp((hand - w[k - 1]).dot(piece) / length, 0.0, length) : 0.0;
      const double distance = (hand - w[k - 1] - (length > 0 ? along / length : 0.0) * piece).squaredNorm();
      if (distance < nearest || (distance == nearest && k < found)) {
        nearest = distance;
        arc = at[k - 1] + along;
        found = k;
      }
      return std::sqrt(distance);
    };
    boxes.search(hand, static_cast<int>(segment), static_cast<int>(std::max(segment, active)),
                 std::numeric_limits<double>::infinity(), measure);
    segment = found;
    return arc;
  }
  // The point at arc length `arc`, sought from segment `from` on: on the first segment whose end
  // is that far along (at[] never decreases), else the last waypoint.
  Vec3 point(const std::vector<Vec3>& w, double arc, std::size_t from) const {
    const auto first = at.begin() + static_cast<std::ptrdiff_t>(from);
    const std::size_t k = from + static_cast<std::size_t>(std::lower_bound(first, at.end() - 1, arc) - first);
    const double length = at[k] - at[k - 1];
    if (arc >= at[k] || length <= 0) return w[k];
    return w[k - 1] + (std::max(0.0, arc - at[k - 1]) / length) * (w[k] - w[k - 1]);
  }
  Vec3 attractor(const Task& task, std::size_t active, const Vec3& hand, double lead) {
    const std::vector<Vec3>& w = task.waypoints;
    if (active == 0 || lead <= 0) return w[active];
    // The hand's nearest point may still lie on a segment before the active one, or past it.
    return point(w, std::min(position(w, hand, active), at[active]) + lead, std::min(segment, active));
  }
};

// The feet as sense() measured them.
void track_feet(const HoldsData& holds, Episode& e) {
  for (const HoldError& err : holds.errors) {
    e.max_foot_slip = std::max(e.max_foot_slip, err.position);
    e.max_foot_tilt = std::max(e.max_foot_tilt, err.rotation);
  }
}

}  // namespace

Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Task& task, const EpisodeOptions& options, const CycleObserver& observe) {
  if (task.waypoints.empty()) throw std::invalid_argument("run_episode: the task has no waypoint");
  const std::vector<double> beyond = lengths_beyond(task.waypoints);
  const std::size_t last = task.waypoints.size() - 1;
  std::size_t active = 0;
  std::optional<Vec3> detour;  // where the hand is sent instead of the active waypoint
  Episode e;
  CycleState state = make_cycle_state(model, q0);
  state.clearance.obstacles = task.obstacles;
  const SharedState& shared = state.agents.shared;
  state.speed.active = task.speed.shape != SpeedProfile::Shape::none;
  state.speed.mode = task.speed.mode;
  const bool detours_allowed = task.obstacles.empty() && !state.speed.active;
  const bool may_retreat = !task.obstacles.empty() && !state.speed.active;  // episode.hpp
  const Vec3 start_hand = world_point(model, state.kinematics, controller.hand);
  // The hand's path, which a minimum-jerk profile spreads over its duration: to the first
  // waypoint, then through the others.
  const double speed_path = (start_hand - task.waypoints[0]).norm() + beyond[0];
  e.min_support_margin = std::numeric_limits<double>::infinity();
  // What the stall detector watches: the distance to the detour during one, else the distance
  // still to go; and its window, where it started and that distance then.
  const auto to_waypoint = [&] { return (shared.hand - task.waypoints[active]).norm(); };
  const auto watched = [&] { return detour ? shared.target_distance : to_waypoint() + beyond[active]; };
  int window_start = 0;
  double watched_at_start = std::numeric_limits<double>::infinity();
  const auto head_for = [&](const Vec3& attractor) {
    retarget(model, state.kinematics, attractor, state.agents);
    window_start = e.cycles;
    watched_at_start = watched();
  };
  const double lead = task.lead * task.switch_radius;
  PathFollower path{std::vector<double>(beyond.size()), SegmentBoxes(task.waypoints)};
  for (std::size_t k = 0; k < beyond.size(); ++k) path.at[k] = beyond[0] - beyond[k];
  for (e.cycles = 0;; ++e.cycles) {
    const Vec3 hand = world_point(model, state.kinematics, controller.hand);
    if (!detour) active = first_not_passed(task, active, hand);
    sense(model, controller, detour ? *detour : path.attractor(task, active, hand, lead), state);
    if (detour && shared.target_distance < task.switch_radius) {
      detour.reset();
      head_for(path.attractor(task, active, shared.hand, lead));
    }
    if (state.speed.active) {
      state.speed.previous_desired = state.speed.desired;
      state.speed.desired = commanded_speed(task.speed, e.cycles * controller.period, speed_path,
                                            to_waypoint() + beyond[active]);
      adapt_speed(controller, state);
    }
    if (observe) observe(state);
    if (options.record) e.trace.push_back(record_of(state, active, detour ? e.detours : 0));
    track_feet(state.holds, e);
    if (shared.balance) e.min_support_margin = std::min(e.min_support_margin, shared.support.edge_distance);
    const double distance_left = to_waypoint();
    e.final_distance = distance_left + beyond[active];
    if (shared.balance && shared.support.edge_distance < 0) {
      e.outcome = Outcome::fell;
      break;
    }
    e.min_clearance_obstacles = std::min(e.min_clearance_obstacles, state.clearance.min_obstacle);
    e.min_clearance_self = std::min(e.min_clearance_self, state.clearance.min_self);
    if (std::min(state.clearance.min_obstacle, state.clearance.min_self) < 0) {
      e.outcome = Outcome::collided;
      break;
    }
    if (active == last && distance_left < options.tolerance) {
      e.outcome = Outcome::reached;
      break;
    }
    if (e.cycles >= options.max_cycles) {
      e.outcome = Outcome::cycle_limit;
      break;
    }
    if (e.cycles == 0 || e.cycles == window_start + options.stall_cycles) {
      const double distance = watched();
      const double progress = watched_at_start - distance;
      const bool detour_left = detours_allowed && active == last && !detour &&
                               e.detours < static_cast<int>(controller.stall_detours.size());
      const bool slow = progress < std::max(options.stall_progress, kDetourPace * distance);
      if (detour && slow) {
        detour.reset();
        head_for(path.attractor(task, active, shared.hand, lead));
      } else if (detour_left && slow) {
        detour = task.waypoints[active] + controller.stall_detours[e.detours++];
        head_for(*detour);
      } else if (may_retreat && active == last && e.detours == 0 && progress < options.stall_progress) {
        detour = start_hand;
        ++e.detours;
        head_for(*detour);
      } else if (progress < options.stall_progress) {
        e.outcome = Outcome::stalled;
        break;
      } else {
        window_start = e.cycles;  // the next window, from here
        watched_at_start = distance;
      }
    }
    e.speed_saturated_cycles += state.speed.saturated;
    state.agents.shared.stops_at_target = !detour && active == last;
    step(model, controller, state);
    e.vetoed_cycles += state.holds.vetoed;
  }
  e.waypoints_passed = static_cast<int>(active) + (e.outcome == Outcome::reached);
  e.path_segments_measured = path.measured;
  if (!shared.balance) e.min_support_margin = 0;
  return e;
}

Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Vec3& target, const EpisodeOptions& options, const CycleObserver& observe) {
  return run_episode(model, controller, q0, point_task(target), options, observe);
}

}  // namespace jointly
