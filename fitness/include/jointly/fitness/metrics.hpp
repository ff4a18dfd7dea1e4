// What a motion costs, measured while an episode runs.
//
//   time        s    simulated time to the end of the episode: cycles x period
//   distance    m    length of the hand's path
//   energy      J    positive mechanical work of the joints. Against gravity: sum over cycles and
//                    joints of |tau_i dq_i|, tau_i the gravity torque at joint i (trapezoidal rule
//                    over the cycle). Kinetic: for every body and cycle, the positive work of a
//                    constant force that changes its COM velocity from one cycle's to the next
//                    (1/2 m v^2 from rest; 1/2 m v^2 again for a reversal v -> -v; nothing for
//                    slowing down). Motors do not recover what they give back: nothing is credited.
//   smoothness  m^2/s^5  integrated squared hand jerk, sum |d^3 hand / dt^3|^2 dt (lower is smoother)
//   max_path_deviation, mean_path_deviation  m  the largest and the mean over the observed states
//               of the hand's distance from the desired path: the polyline from where the hand
//               starts through the task's waypoints in order (for a point target, the straight
//               line to it). What following a trajectory (paper, section 5.2) is judged on.
//   chatter     1/s  joint reversals per second, averaged over the joints: a step of joint i is
//                    significant when |dq_i| > kChatterStep, and it is a reversal when its sign is
//                    opposite to that of joint i's last significant step. Smaller steps neither
//                    count nor reset it, so +, 0, 0, - is one reversal and +, -, + two: a joint
//                    cannot hide a back and forth behind a cycle at rest. A joint that turns once,
//                    smoothly, counts once too, and in a 0.1 s episode that alone reads as 10 per
//                    second. Each joint's count is divided by the episode's time.
//   chatter_worst_joint  1/s  the same for the joint that reverses most
//   speed_error m/s  under speed control (core/speed.hpp), the RMS of the measured minus the desired
//                    hand speed over the steps that start kSpeedSettling s or more into the episode
//                    (each step's measured speed against the desired speed it was taken for);
//                    0 without speed control or before any such step
#pragma once

#include <jointly/core/episode.hpp>
#include <jointly/core/segment_boxes.hpp>
#include <jointly/core/task.hpp>

#include <vector>

namespace jointly {

struct MotionMetrics {
  double time = 0;
  double distance = 0;
  double energy = 0;
  double smoothness = 0;
  double max_path_deviation = 0;
  double mean_path_deviation = 0;
  double chatter = 0;
  double chatter_worst_joint = 0;
  double speed_error = 0;
};

// The joint that reverses most in an episode (the first of equals, in the model's order) and how
// many times it reverses: the count behind chatter_worst_joint, so that 4 per second in a 0.5 s
// episode reads as the two turns it is. joint is -1 when no joint reverses.
struct WorstReversingJoint {
  int joint = -1;
  int reversals = 0;
};

inline constexpr double kChatterStep = 1e-4;  // rad (or m) per cycle: smaller steps are not chatter
inline constexpr double kSpeedSettling = 0.2;  // s: the speed error leaves out the start

inline constexpr double kGravity = 9.81;  // m/s^2, along -z of the world frame

// The hand's distance from the desired path, observed state by state; the first hand position
// observed is where the path starts. The distance is the smallest over all of the path's segments
// (a hand that cuts a corner through a later segment is on the path), sought through the boxes of
// the waypoints' segments (core/segment_boxes.hpp): an observation measures the few segments whose
// boxes could hold a nearer point, not all of them, and gets the same smallest distance.
class PathDeviation {
 public:
  explicit PathDeviation(const std::vector<Vec3>& waypoints);
  void observe(const Vec3& hand);
  double max() const { return max_; }
  double mean() const { return seen_ > 0 ? sum_ / seen_ : 0.0; }
  // The segments measured (segment_distance) in all observations so far: the work, for tests.
  long long segments_measured() const { return measured_; }

 private:
  std::vector<Vec3> waypoints_;
  SegmentBoxes boxes_;  // of the waypoints' segments; the start's segment is measured apart
  Vec3 start_ = Vec3::Zero();
  double max_ = 0, sum_ = 0;
  int seen_ = 0;
  long long measured_ = 0;
};

// Distance from p to the segment [a, b].
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

// Accumulates the metrics from the states an episode of `task` hands its observer.
class MetricsRecorder {
 public:
  MetricsRecorder(const Model& model, double period, const Task& task);
  void observe(const CycleState& state);
  MotionMetrics metrics() const;  // of the states observed so far
  WorstReversingJoint worst_reversing_joint() const;  // so far

 private:
  void count_reversals(const Eigen::VectorXd& q);  // needs previous_q_

  const Model& model_;
  double period_;
  double period_cubed_;  // for the jerk, once rather than every cycle
  int cycles_seen_ = 0;
  MotionMetrics metrics_;  // the sums; metrics() adds the ratios
  Eigen::VectorXd previous_q_, previous_torque_, torque_;
  std::vector<Vec3> previous_coms_, previous_velocities_;
  PathDeviation deviation_;
  Vec3 hands_[4];  // the last four hand positions, newest first
  Eigen::VectorXd last_significant_step_;  // per joint, 0 before the first
  Eigen::VectorXd reversals_;
  double previous_desired_speed_ = 0;
  double speed_error_squares_ = 0;
  int speed_samples_ = 0;

  void observe_speed(const CycleState& state);
};

// The positive work a constant force does to take a body of `mass` from velocity v1 to v2.
double positive_work_to_change_velocity(double mass, const Vec3& v1, const Vec3& v2);

// Gravity torque at every joint: the derivative of the potential energy M g z_COM, from what each
// agent knows of its subtree: the moment derivatives its gradients computed in this cycle's
// sense() (agent_gradients), not computed a second time.
void gravity_torques(const Model& model, const CycleState& state, Eigen::VectorXd& torque);

}  // namespace jointly
