#include <jointly/fitness/metrics.hpp>

#include <cmath>

namespace jointly {

void gravity_torques(const Model& model, const CycleState& state, Eigen::VectorXd& torque) {
  for (int i = 0; i < model.size(); ++i) {
    const JointModel& joint = model.joints[i];
    const Subtree& sub = state.agents.subtree[i];
    const Mat3& r = state.kinematics.world_from_body[i].rotation;
    const Vec3 d_moment = joint.type == JointType::revolute ? Vec3(r * joint.axis.cross(sub.first_moment))
                                                            : Vec3(r * joint.axis * sub.mass);
    torque[i] = kGravity * d_moment.z();
  }
}

MetricsRecorder::MetricsRecorder(const Model& model, double period)
    : model_(model), period_(period), torque_(Eigen::VectorXd::Zero(model.size())),
      previous_coms_(model.size()) {}

void MetricsRecorder::observe(const CycleState& state) {
  const Data& d = state.kinematics;
  gravity_torques(model_, state, torque_);
  double kinetic = 0;
  for (int b = 0; b < model_.size(); ++b) {
    const Vec3 com = d.world_from_body[b].act(model_.bodies[b].com);
    if (cycles_seen_ > 0) kinetic += 0.5 * model_.bodies[b].mass * ((com - previous_coms_[b]) / period_).squaredNorm();
    previous_coms_[b] = com;
  }
  for (int k = 3; k > 0; --k) hands_[k] = hands_[k - 1];
  hands_[0] = state.agents.shared.hand;
  if (cycles_seen_ > 0) {
    metrics_.time += period_;
    metrics_.distance += (hands_[0] - hands_[1]).norm();
    for (int i = 0; i < model_.size(); ++i)
      metrics_.energy += std::abs(0.5 * (torque_[i] + previous_torque_[i]) * (d.q[i] - previous_q_[i]));
    metrics_.energy += std::max(0.0, kinetic - previous_kinetic_);
  }
  if (cycles_seen_ >= 3) {
    const Vec3 jerk = (hands_[0] - 3 * hands_[1] + 3 * hands_[2] - hands_[3]) / std::pow(period_, 3);
    metrics_.smoothness += jerk.squaredNorm() * period_;
  }
  previous_q_ = d.q;
  previous_torque_ = torque_;
  previous_kinetic_ = kinetic;
  ++cycles_seen_;
}

}  // namespace jointly
