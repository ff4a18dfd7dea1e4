#include <jointly/fitness/metrics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jointly {

void gravity_torques(const Model& model, const CycleState& state, Eigen::VectorXd& torque) {
  for (int i = 0; i < model.size(); ++i)
    torque[i] = kGravity * state.agents.moment_derivatives[i].z();
}

double positive_work_to_change_velocity(double mass, const Vec3& v1, const Vec3& v2) {
  // A constant force takes the body from v1 to v2: v(s) = v1 + s d, power m d.v(s), s in [0, 1].
  const Vec3 d = v2 - v1;
  const double a = d.dot(v1), b = d.squaredNorm();
  if (b == 0) return 0;
  const double s0 = std::clamp(-a / b, 0.0, 1.0);  // where the power turns positive
  return mass * (a * (1 - s0) + 0.5 * b * (1 - s0 * s0));
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

PathDeviation::PathDeviation(const std::vector<Vec3>& waypoints) : waypoints_(waypoints), boxes_(waypoints) {}

void PathDeviation::observe(const Vec3& hand) {
  if (seen_ == 0) start_ = hand;
  double distance = std::numeric_limits<double>::infinity();  // no segment without a waypoint
  if (!waypoints_.empty()) {
    distance = std::min(distance, segment_distance(hand, start_, waypoints_.front()));
    ++measured_;
    distance = boxes_.search(hand, 1, static_cast<int>(waypoints_.size()) - 1, distance, [&](int k) {
      ++measured_;
      return segment_distance(hand, waypoints_[static_cast<std::size_t>(k) - 1], waypoints_[static_cast<std::size_t>(k)]);
    });
  }
  max_ = std::max(max_, distance);
  sum_ += distance;
  ++seen_;
}

MetricsRecorder::MetricsRecorder(const Model& model, double period, const Task& task)
    : model_(model), period_(period), period_cubed_(std::pow(period, 3)),
      previous_torque_(Eigen::VectorXd::Zero(model.size())), torque_(Eigen::VectorXd::Zero(model.size())),
      previous_coms_(model.size()), previous_velocities_(model.size(), Vec3::Zero()), deviation_(task.waypoints),
      last_significant_step_(Eigen::VectorXd::Zero(model.size())), reversals_(Eigen::VectorXd::Zero(model.size())) {}

void MetricsRecorder::count_reversals(const Eigen::VectorXd& q) {
  for (int i = 0; i < model_.size(); ++i) {
    const double dq = q[i] - previous_q_[i];
    if (std::abs(dq) <= kChatterStep) continue;
    if (dq * last_significant_step_[i] < 0) ++reversals_[i];
    last_significant_step_[i] = dq;
  }
}

void MetricsRecorder::observe(const CycleState& state) {
  const Data& d = state.kinematics;
  gravity_torques(model_, state, torque_);
  double kinetic_work = 0;
  for (int b = 0; b < model_.size(); ++b) {
    const Vec3 com = d.world_from_body[b].act(model_.bodies[b].com);
    const Vec3 velocity = cycles_seen_ > 0 ? Vec3((com - previous_coms_[b]) / period_) : Vec3::Zero();
    kinetic_work += positive_work_to_change_velocity(model_.bodies[b].mass, previous_velocities_[b], velocity);
    previous_coms_[b] = com;
    previous_velocities_[b] = velocity;
  }
  for (int k = 3; k > 0; --k) hands_[k] = hands_[k - 1];
  hands_[0] = state.agents.shared.hand;
  if (cycles_seen_ > 0) {
    metrics_.time += period_;
    metrics_.distance += (hands_[0] - hands_[1]).norm();
    for (int i = 0; i < model_.size(); ++i)
      metrics_.energy += std::abs(0.5 * (torque_[i] + previous_torque_[i]) * (d.q[i] - previous_q_[i]));
    metrics_.energy += kinetic_work;
    count_reversals(d.q);
  }
  if (cycles_seen_ >= 3) {
    const Vec3 jerk = (hands_[0] - 3 * hands_[1] + 3 * hands_[2] - hands_[3]) / period_cubed_;
    metrics_.smoothness += jerk.squaredNorm() * period_;
  }
  deviation_.observe(hands_[0]);
  observe_speed(state);
  previous_q_ = d.q;
  previous_torque_.swap(torque_);  // gravity_torques() overwrites all of torque_ next cycle
  ++cycles_seen_;
}

MotionMetrics MetricsRecorder::metrics() const {
  // The ratios of what observe() sums, taken once when read instead of in every cycle.
  MotionMetrics m = metrics_;
  m.max_path_deviation = deviation_.max();
  m.mean_path_deviation = deviation_.mean();
  if (model_.size() > 0 && cycles_seen_ > 1) {  // then count_reversals() ran and m.time > 0
    m.chatter = reversals_.mean() / m.time;
    m.chatter_worst_joint = reversals_.maxCoeff() / m.time;
  }
  if (speed_samples_ > 0) m.speed_error = std::sqrt(speed_error_squares_ / speed_samples_);
  return m;
}

WorstReversingJoint MetricsRecorder::worst_reversing_joint() const {
  WorstReversingJoint w;
  for (int i = 0; i < reversals_.size(); ++i)
    if (reversals_[i] > w.reversals) w = {i, static_cast<int>(reversals_[i])};
  return w;
}

void MetricsRecorder::observe_speed(const CycleState& state) {
  if (!state.speed.active) return;
  const double step_start = (cycles_seen_ - 1) * period_;  // of the step that the shared velocity measured
  if (cycles_seen_ > 0 && step_start >= kSpeedSettling - 1e-9 * period_) {
    const double error = state.agents.shared.hand_velocity.norm() - previous_desired_speed_;
    speed_error_squares_ += error * error;
    ++speed_samples_;
  }
  previous_desired_speed_ = state.speed.desired;
}

}  // namespace jointly
