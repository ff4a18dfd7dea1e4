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

// How the foot moves per unit motion of each joint in `joints` (world frame: linear, angular).
LegJacobian foot_jacobian(const Model& model, const Data& data, const FootHold& hold, const std::vector<int>& joints) {
  const Vec3 foot = (world_frame(model, data, hold.body) * hold.sole_offset).translation;
  LegJacobian jac(6, static_cast<int>(joints.size()));
  for (int c = 0; c < jac.cols(); ++c) {
    const int j = joints[c];
    const Frame& f = data.world_from_body[j];
    const Vec3 w = f.rotation * model.joints[j].axis;
    if (model.joints[j].type == JointType::revolute)
      jac.col(c) << w.cross(foot - f.translation), w;
    else
      jac.col(c) << w, Vec3::Zero();
  }
  return jac;
}

LegJacobian leg_jacobian(const Model& model, const Data& data, const FootHold& hold) {
  return foot_jacobian(model, data, hold, hold.leg);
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

using LegResponse = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxLegJoints, kMaxLegJoints>;
using HipStep = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegJoints, 1>;

// R = -J_leg^+ J_hip: the leg's joint motion per unit motion of each hip carrier.
LegResponse leg_response(const Model& model, const Data& data, const FootHold& hold) {
  const LegJacobian leg = leg_jacobian(model, data, hold);
  const LegJacobian hips = foot_jacobian(model, data, hold, hold.hips);
  Eigen::Matrix<double, 6, 6> normal;
  normal.noalias() = leg * leg.transpose();
  normal.diagonal().array() += kDamping;
  const LegJacobian solved = normal.llt().solve(hips);
  return -(leg.transpose() * solved);
}

}  // namespace

bool fit_hip_step(const Model& model, const Data& data, const FootHold& hold, double period, Eigen::VectorXd& step) {
  const int legs = static_cast<int>(hold.leg.size()), hips = static_cast<int>(hold.hips.size());
  if (legs == 0 || hips == 0 || legs > kMaxLegJoints || hips > kMaxLegJoints) return false;
  const LegResponse response = leg_response(model, data, hold);
  HipStep d(hips);
  for (int c = 0; c < hips; ++c) d[c] = step[hold.hips[c]];
  // Every joint, in the leg and among the hip carriers, may move within its limits and its speed;
  // zero motion is always allowed. Alternating projections onto these sets (the leg's through R,
  // the carriers' directly) until the step fits them all.
  constexpr double kSpeedShare = 0.98, kLimitMargin = 1e-9;  // room for what the first order misses
  auto allowed = [&](int joint_index, double share, double& low, double& high) {
    const JointModel& joint = model.joints[joint_index];
    const double q = data.q[joint_index], reach = share * joint.max_speed * period;
    low = std::min(0.0, std::max(joint.lower + kLimitMargin - q, -reach));
    high = std::max(0.0, std::min(joint.upper - kLimitMargin - q, reach));
  };
  constexpr int kSweeps = 8;
  bool fitted = false;
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    bool moved = false;
    for (int c = 0; c < hips; ++c) {
      double low, high;
      allowed(hold.hips[c], 1.0, low, high);
      d[c] = std::clamp(d[c], low, high);
    }
    for (int r = 0; r < legs; ++r) {
      double low, high;
      allowed(hold.leg[r], kSpeedShare, low, high);
      const auto row = response.row(r);
      const double asked = row.dot(d), norm2 = row.squaredNorm();
      if (norm2 == 0 || (asked >= low && asked <= high)) continue;
      d += ((asked < low ? low : high) - asked) / norm2 * row.transpose();  // onto the nearest allowed step
      moved = true;
    }
    fitted = fitted || moved;
    if (!moved) break;
  }
  for (int c = 0; c < hips; ++c) {
    double low, high;
    allowed(hold.hips[c], 1.0, low, high);
    step[hold.hips[c]] = std::clamp(d[c], low, high);  // the carriers' own limits come last: always kept
    d[c] = step[hold.hips[c]];
  }
  // The leg's own first-order answer: where its Newton iteration starts.
  const LegStep predicted = response * d;
  for (int r = 0; r < legs; ++r) step[hold.leg[r]] = predicted[r];
  return fitted;
}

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
