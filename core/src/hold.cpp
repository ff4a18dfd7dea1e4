#include <jointly/core/hold.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace jointly {
namespace {

constexpr int kMaxLegJoints = 12;
using Twist = Eigen::Matrix<double, 6, 1>;
using LegJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxLegJoints>;
using LegStep = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegJoints, 1>;

constexpr int kMaxIterations = 8;
constexpr double kPositionTolerance = 1e-10;  // m
constexpr double kRotationTolerance = 1e-10;  // rad
constexpr double kDamping = 1e-12;            // keeps the solve defined at a straight knee

// Error of the foot, in the world frame: translation, then rotation. The rotation error is the
// axis times the sine of the angle (the skew part of the error rotation): the angle itself to
// first order, which is all a Newton step needs, and no trigonometry.
Twist foot_twist(const Model& model, const Data& data, const FootHold& hold) {
  const Frame foot = world_frame(model, data, hold.body) * hold.sole_offset;
  const Mat3 r = hold.world_pose.rotation * foot.rotation.transpose();
  Twist e;
  e << hold.world_pose.translation - foot.translation,
      0.5 * Vec3(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return e;
}

LegJacobian leg_jacobian(const Model& model, const Data& data, const FootHold& hold) {
  const Vec3 foot = (world_frame(model, data, hold.body) * hold.sole_offset).translation;
  LegJacobian jac(6, static_cast<int>(hold.leg.size()));
  for (int c = 0; c < jac.cols(); ++c) {
    const int j = hold.leg[c];
    const Frame& f = data.world_from_body[j];
    const Vec3 w = f.rotation * model.joints[j].axis;
    if (model.joints[j].type == JointType::revolute)
      jac.col(c) << w.cross(foot - f.translation), w;
    else
      jac.col(c) << w, Vec3::Zero();
  }
  return jac;
}

HoldResult judge(const Model& model, const Data& data, const FootHold& hold, const Eigen::VectorXd& q_before,
                 double period) {
  HoldResult r{true, true, 0.0};
  for (int j : hold.leg) {
    const JointModel& joint = model.joints[j];
    const double q = data.q[j];
    r.within_range = r.within_range && q >= joint.lower && q <= joint.upper;
    r.speed_ratio = std::max(r.speed_ratio, std::abs(q - q_before[j]) / (joint.max_speed * period));
  }
  return r;
}

// Damped least squares, J^T (J J^T + lambda I)^-1 e: the Newton step where J is regular, still
// defined where it is not. Written for any J so that the six-joint leg gets fixed-size code.
template <class Jacobian>
auto damped_step(const Jacobian& jac, const Twist& e) {
  Eigen::Matrix<double, 6, 6> normal;
  normal.noalias() = jac * jac.transpose();
  normal.diagonal().array() += kDamping;
  return (jac.transpose() * normal.llt().solve(e)).eval();
}

}  // namespace

HoldError hold_error(const Model& model, const Data& data, const FootHold& hold) {
  const Twist e = foot_twist(model, data, hold);
  return {e.head<3>().norm(), e.tail<3>().norm()};
}

HoldResult restore_hold(const Model& model, Data& data, const FootHold& hold,
                        const Eigen::VectorXd& q_before, double period) {
  if (hold.leg.empty() || static_cast<int>(hold.leg.size()) > kMaxLegJoints) return {};
  const int first = hold.leg.front(), last = model.joints[first].subtree_end;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Twist e = foot_twist(model, data, hold);
    if (e.head<3>().norm() < kPositionTolerance && e.tail<3>().norm() < kRotationTolerance)
      return judge(model, data, hold, q_before, period);
    const LegJacobian jac = leg_jacobian(model, data, hold);
    const LegStep dq = jac.cols() == 6 ? LegStep(damped_step(Eigen::Matrix<double, 6, 6>(jac), e)) : damped_step(jac, e);
    for (int c = 0; c < dq.size(); ++c) move_joint(model, data, hold.leg[c], dq[c]);
    forward_kinematics(model, data, first, last);
  }
  return {};
}

}  // namespace jointly
