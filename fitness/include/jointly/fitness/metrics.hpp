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
//   speed_error m/s  under speed control (core/speed.hpp), the RMS of the measured minus the desired
//                    hand speed over the steps that start kSpeedSettling s or more into the episode
//                    (each step's measured speed against the desired speed it was taken for);
//                    0 without speed control or before any such step
#pragma once

#include <jointly/core/episode.hpp>

#include <vector>

namespace jointly {

struct MotionMetrics {
  double time = 0;
  double distance = 0;
  double energy = 0;
  double smoothness = 0;
  double speed_error = 0;
};

inline constexpr double kSpeedSettling = 0.2;  // s: the speed error leaves out the start

inline constexpr double kGravity = 9.81;  // m/s^2, along -z of the world frame

// Accumulates the metrics from the states an episode hands its observer.
class MetricsRecorder {
 public:
  MetricsRecorder(const Model& model, double period);
  void observe(const CycleState& state);
  const MotionMetrics& metrics() const { return metrics_; }

 private:
  const Model& model_;
  double period_;
  int cycles_seen_ = 0;
  MotionMetrics metrics_;
  Eigen::VectorXd previous_q_, previous_torque_, torque_;
  std::vector<Vec3> previous_coms_, previous_velocities_;
  Vec3 hands_[4];  // the last four hand positions, newest first
  double previous_desired_speed_ = 0;
  double speed_error_squares_ = 0;
  int speed_samples_ = 0;

  void observe_speed(const CycleState& state);
};

// The positive work a constant force does to take a body of `mass` from velocity v1 to v2.
double positive_work_to_change_velocity(double mass, const Vec3& v1, const Vec3& v2);

// Gravity torque at every joint: the derivative of the potential energy M g z_COM, from what each
// agent knows of its subtree.
void gravity_torques(const Model& model, const CycleState& state, Eigen::VectorXd& torque);

}  // namespace jointly
