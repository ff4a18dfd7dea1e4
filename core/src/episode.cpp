#include <jointly/core/episode.hpp>

#include <algorithm>
#include <limits>

namespace jointly {

std::string_view outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::reached: return "reached";
    case Outcome::fell: return "fell";
    case Outcome::stalled: return "stalled";
    case Outcome::cycle_limit: return "cycle_limit";
  }
  return "unknown";
}

namespace {

CycleRecord record_of(const CycleState& s) {
  const SharedState& sh = s.agents.shared;
  const SpeedData& sp = s.speed;
  return {s.kinematics.q, sh.hand, sh.com, sh.balance ? sh.support.gamma : 1.0, sh.target_distance,
          sh.com_distance, sh.support.edge_distance, sh.hand_velocity.norm(), sp.active ? sp.desired : 0.0,
          sp.active ? sp.gain : Eigen::VectorXd()};
}

// The length of the polyline from the hand through every waypoint.
double path_length(const Vec3& hand, const std::vector<Vec3>& waypoints) {
  double length = 0;
  Vec3 from = hand;
  for (const Vec3& w : waypoints) {
    length += (w - from).norm();
    from = w;
  }
  return length;
}

// The feet as sense() measured them.
void track_feet(const HoldsData& holds, Episode& e) {
  for (const HoldError& err : holds.errors) {
    e.max_foot_slip = std::max(e.max_foot_slip, err.position);
    e.max_foot_tilt = std::max(e.max_foot_tilt, err.rotation);
  }
}

}  // namespace

Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Vec3& target, const EpisodeOptions& options, const CycleObserver& observe) {
  return run_episode(model, controller, q0, point_task(target), options, observe);
}

Episode run_episode(const Model& model, const Controller& controller, const Eigen::VectorXd& q0,
                    const Task& task, const EpisodeOptions& options, const CycleObserver& observe) {
  Episode e;
  const Vec3& target = task.target();
  CycleState state = make_cycle_state(model, q0);
  const SharedState& shared = state.agents.shared;
  state.speed.active = task.speed.shape != SpeedProfile::Shape::none;
  state.speed.mode = task.speed.mode;
  const double speed_path = path_length(world_point(model, state.kinematics, controller.hand), task.waypoints);
  e.min_support_margin = std::numeric_limits<double>::infinity();
  double distance_at_checkpoint = std::numeric_limits<double>::infinity();
  for (e.cycles = 0;; ++e.cycles) {
    sense(model, controller, target, state);
    if (state.speed.active) {
      state.speed.desired = desired_speed(task.speed, e.cycles * controller.period, speed_path);
      adapt_speed(controller, state);
    }
    if (observe) observe(state);
    if (options.record) e.trace.push_back(record_of(state));
    track_feet(state.holds, e);
    if (shared.balance) e.min_support_margin = std::min(e.min_support_margin, shared.support.edge_distance);
    e.final_distance = shared.target_distance;
    if (shared.balance && shared.support.edge_distance < 0) {
      e.outcome = Outcome::fell;
      break;
    }
    if (shared.target_distance < options.tolerance) {
      e.outcome = Outcome::reached;
      break;
    }
    if (e.cycles >= options.max_cycles) {
      e.outcome = Outcome::cycle_limit;
      break;
    }
    if (e.cycles % options.stall_cycles == 0) {
      if (distance_at_checkpoint - shared.target_distance < options.stall_progress && e.cycles > 0) {
        e.outcome = Outcome::stalled;
        break;
      }
      distance_at_checkpoint = shared.target_distance;
    }
    e.speed_saturated_cycles += state.speed.saturated;
    step(model, controller, state);
    e.vetoed_cycles += state.holds.vetoed;
  }
  if (!shared.balance) e.min_support_margin = 0;
  return e;
}

}  // namespace jointly
