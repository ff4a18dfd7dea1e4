#include <jointly/core/hold.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace jointly {
namespace {

constexpr int kMaxLegJoints = 12;
using Twist = Eigen::Matrix<double, 6, 1>;
using FootJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxLegJoints>;
using JointStep = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegJoints, 1>;
using LegResponse = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxLegJoints, kMaxLegJoints>;
// At most six foot-motion directions are out of a leg's reach.
using BlockedRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxLegJoints>;
using BlockedValues = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
using BlockedGram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;

constexpr int kMaxIterations = 8;
constexpr double kPositionTolerance = 1e-10;  // m
constexpr double kRotationTolerance = 1e-10;  // rad
// What a leg with fewer than six free joints may leave of the foot error after a cycle: the
// second-order part of the hips' step, which the next cycle's veto takes back.
constexpr double kPositionSlack = 5e-4;  // m
constexpr double kRotationSlack = 5e-3;  // rad
constexpr double kSettled = 1e-12;       // rad: a Newton step this small changes nothing more
constexpr double kDamping = 1e-12;       // keeps the solves defined at a straight knee

// The joints of a list that are not locked, in the list's order.
struct FreeJoints {
  std::array<int, kMaxLegJoints> index{};
  int size = 0;
};

FreeJoints free_joints(const std::vector<int>& joints, const std::vector<char>& locked) {
  FreeJoints free;
  for (int j : joints)
    if (!locked[j]) free.index[free.size++] = j;
  return free;
}

// Error of the foot, in the world frame: translation, then rotation. The rotation error is the
// axis times the sine of the angle (the skew part of the error rotation): the angle itself to
// first order, which is all a Newton step needs, and no trigonometry.
Twist foot_twist(const Model& model, const Data& data, const HoldModel& hold) {
  const Frame foot = world_frame(model, data, hold.body) * hold.sole_offset;
  const Mat3 r = hold.world_pose.rotation * foot.rotation.transpose();
  Twist e;
  e << hold.world_pose.translation - foot.translation,
      0.5 * Vec3(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return e;
}

HoldError error_of(const Twist& e) { return {e.head<3>().norm(), e.tail<3>().norm()}; }

// How the foot moves per unit motion of each joint in `joints` (world frame: linear, angular).
FootJacobian foot_jacobian(const Model& model, const Data& data, const HoldModel& hold, const FreeJoints& joints) {
  const Vec3 foot = (world_frame(model, data, hold.body) * hold.sole_offset).translation;
  FootJacobian jac(6, joints.size);
  for (int c = 0; c < joints.size; ++c) {
    const int j = joints.index[c];
    const Frame& f = data.world_from_body[j];
    const Vec3 w = f.rotation * model.joints[j].axis;
    if (model.joints[j].type == JointType::revolute)
      jac.col(c) << w.cross(foot - f.translation), w;
    else
      jac.col(c) << w, Vec3::Zero();
  }
  return jac;
}

HoldResult judge(const Model& model, const Data& data, const HoldModel& hold, const Eigen::VectorXd& q_before,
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

// J^+ rhs by damped least squares: J^T (J J^T + lambda I)^-1 rhs when the leg has six joints or
// more (the Newton step where J is regular, still defined where it is not), (J^T J + lambda I)^-1
// J^T rhs when it has fewer (the least-squares step: what its joints can do of rhs). Written for
// any J so that the six-joint leg gets fixed-size code.
template <class Jacobian, class Rhs>
auto pseudo_inverse_times(const Jacobian& jac, const Rhs& rhs) {
  using Result = Eigen::Matrix<double, Eigen::Dynamic, Rhs::ColsAtCompileTime, Eigen::ColMajor, kMaxLegJoints,
                               Rhs::MaxColsAtCompileTime>;
  if (jac.cols() >= 6) {
    Eigen::Matrix<double, 6, 6> normal;
    normal.noalias() = jac * jac.transpose();
    normal.diagonal().array() += kDamping;
    return Result(jac.transpose() * normal.llt().solve(rhs));
  }
  LegResponse normal = jac.transpose() * jac;
  normal.diagonal().array() += kDamping;
  return Result(normal.llt().solve(jac.transpose() * rhs));
}

// The hip steps d whose foot motion J_hip d the free leg joints can undo, and that take back the
// foot error e where they cannot: A d = b, with the rows of A = N^T J_hip and b = N^T e, where the
// columns of N span the foot motions out of the range of J_leg. No constraint when the leg has six
// free joints or more.
struct FollowableSteps {
  BlockedRows a;
  BlockedValues b;
  BlockedGram gram_inverse;  // (A A^T)^+
  JointStep smallest;        // A^+ b: the smallest such step

  bool constrained() const { return a.rows() > 0; }
  double residual(const JointStep& d) const { return constrained() ? (a * d - b).lpNorm<Eigen::Infinity>() : 0.0; }
  // Onto A d = b, as little as it takes.
  void project(JointStep& d) const {
    if (constrained()) d -= a.transpose() * (gram_inverse * (a * d - b));
  }
};

FollowableSteps followable_steps(const FootJacobian& leg, const FootJacobian& hips, const Twist& e) {
  FollowableSteps f;
  const int blocked = std::max(0, 6 - static_cast<int>(leg.cols()));
  f.a.resize(blocked, hips.cols());
  f.b.resize(blocked);
  f.gram_inverse.resize(blocked, blocked);
  f.smallest = JointStep::Zero(hips.cols());
  if (blocked == 0) return f;
  // The eigenvectors of J_leg J_leg^T with its 6 - k smallest eigenvalues (zero) span the foot
  // motions that k leg joints cannot produce.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> leg_gram(
      (leg * leg.transpose()).eval());
  const auto blocked_motion = leg_gram.eigenvectors().leftCols(blocked);
  f.a.noalias() = blocked_motion.transpose() * hips;
  f.b.noalias() = blocked_motion.transpose() * e;
  // A pseudo-inverse: the hips may be unable to move the foot in some blocked direction at all.
  const Eigen::SelfAdjointEigenSolver<BlockedGram> hip_gram((f.a * f.a.transpose()).eval());
  const auto& values = hip_gram.eigenvalues();
  const double cutoff = 1e-12 * std::max(values.maxCoeff(), 1e-12);
  BlockedValues inverse_values(blocked);
  for (int k = 0; k < blocked; ++k) inverse_values[k] = values[k] > cutoff ? 1 / values[k] : 0.0;
  f.gram_inverse.noalias() = hip_gram.eigenvectors() * inverse_values.asDiagonal() * hip_gram.eigenvectors().transpose();
  f.smallest.noalias() = f.a.transpose() * (f.gram_inverse * f.b);
  return f;
}

bool within_slack(const HoldError& error, const HoldError& before) {
  return error.position <= std::max(kPositionSlack, before.position) &&
         error.rotation <= std::max(kRotationSlack, before.rotation);
}

}  // namespace

HoldModel make_hold(const Model& model, std::string link, int body, const Frame& sole_offset,
                    const Frame& world_pose, const BodyPoint& hand) {
  HoldModel hold{std::move(link), {}, {}, body, sole_offset, world_pose};
  if (body < 0) return hold;
  const std::vector<int> hand_path = hand.body < 0 ? std::vector<int>{} : model.path_from_root(hand.body);
  // The hand's path and the foot's share their root side; the rest of the foot's path is the leg.
  for (int j : model.path_from_root(body))
    if (std::find(hand_path.begin(), hand_path.end(), j) == hand_path.end()) hold.leg.push_back(j);
  if (hold.leg.empty()) return hold;
  const int hip = model.joints[hold.leg.front()].parent;
  if (hip >= 0) hold.hips = model.path_from_root(hip);
  return hold;
}

Holds make_holds(const Model& model, std::vector<HoldModel> feet) {
  Holds h{std::move(feet), std::vector<char>(model.size(), 0), std::vector<char>(model.size(), 0)};
  for (const HoldModel& foot : h.feet) {
    if (foot.leg.empty()) throw std::invalid_argument("foot hold '" + foot.link + "' has no leg to hold it");
    for (int j : foot.leg) h.held[j] = 1;
    for (int j : foot.hips) h.carries_hips[j] = 1;
  }
  return h;
}

HoldsData make_holds_data(const Model& model) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.size());
  return {{}, zero, zero, zero, zero, false};
}

HoldError hold_error(const Model& model, const Data& data, const HoldModel& hold) {
  return error_of(foot_twist(model, data, hold));
}

void measure_holds(const Model& model, const Data& data, const Holds& holds, HoldsData& hd) {
  hd.errors.resize(holds.feet.size());
  for (std::size_t k = 0; k < holds.feet.size(); ++k) hd.errors[k] = hold_error(model, data, holds.feet[k]);
}

bool fit_hip_step(const Model& model, const Data& data, const HoldModel& hold, const std::vector<char>& locked,
                  double period, Eigen::VectorXd& step) {
  if (hold.leg.empty() || hold.hips.empty() || hold.leg.size() > kMaxLegJoints || hold.hips.size() > kMaxLegJoints)
    return false;
  for (int j : hold.leg) step[j] = 0;  // the free leg joints get their predicted answer below
  const FreeJoints legs = free_joints(hold.leg, locked), hips = free_joints(hold.hips, locked);
  if (hips.size == 0) return false;
  const FootJacobian leg_jac = foot_jacobian(model, data, hold, legs);
  const FootJacobian hip_jac = foot_jacobian(model, data, hold, hips);
  const LegResponse response = -pseudo_inverse_times(leg_jac, hip_jac);
  const FollowableSteps followable = followable_steps(leg_jac, hip_jac, foot_twist(model, data, hold));
  JointStep d(hips.size);
  for (int c = 0; c < hips.size; ++c) d[c] = step[hips.index[c]];
  // Every free joint, in the leg and among the hip carriers, may move within its limits and its
  // speed; zero motion is always allowed. Alternating projections onto these sets (the leg's
  // through R, the carriers' directly) and onto the followable steps until the step fits them all.
  constexpr double kSpeedShare = 0.98, kLimitMargin = 1e-9;  // room for what the first order misses
  auto allowed = [&](int joint_index, double share, double& low, double& high) {
    const JointModel& joint = model.joints[joint_index];
    const double q = data.q[joint_index], reach = share * joint.max_speed * period;
    low = std::min(0.0, std::max(joint.lower + kLimitMargin - q, -reach));
    high = std::max(0.0, std::min(joint.upper - kLimitMargin - q, reach));
  };
  constexpr int kSweeps = 8;
  constexpr double kFollowed = 1e-12;  // a residual of A d = b this small is followed
  bool fitted = false, fits = false;
  for (int sweep = 0; sweep < kSweeps && !fits; ++sweep) {
    bool moved = followable.residual(d) > kFollowed;
    followable.project(d);
    for (int c = 0; c < hips.size; ++c) {
      double low, high;
      allowed(hips.index[c], 1.0, low, high);
      moved = moved || d[c] < low || d[c] > high;
      d[c] = std::clamp(d[c], low, high);
    }
    for (int r = 0; r < legs.size; ++r) {
      double low, high;
      allowed(legs.index[r], kSpeedShare, low, high);
      const auto row = response.row(r);
      const double asked = row.dot(d), norm2 = row.squaredNorm();
      if (norm2 == 0 || (asked >= low && asked <= high)) continue;
      d += ((asked < low ? low : high) - asked) / norm2 * row.transpose();  // onto the nearest allowed step
      moved = true;
    }
    fitted = fitted || moved;
    fits = !moved;
  }
  if (!fits) {
    // What still does not fit after the sweeps is scaled down towards the smallest followable
    // step: d = smallest + t (d - smallest), the largest t in [0, 1] that every set allows.
    followable.project(d);
    const JointStep along = d - followable.smallest;
    double t = 1;
    auto keep_within = [&t](double at_start, double slope, double low, double high) {
      if (slope > 0 && at_start + t * slope > high) t = std::max(0.0, (high - at_start) / slope);
      if (slope < 0 && at_start + t * slope < low) t = std::max(0.0, (low - at_start) / slope);
    };
    for (int c = 0; c < hips.size; ++c) {
      double low, high;
      allowed(hips.index[c], 1.0, low, high);
      keep_within(followable.smallest[c], along[c], low, high);
    }
    for (int r = 0; r < legs.size; ++r) {
      double low, high;
      allowed(legs.index[r], kSpeedShare, low, high);
      keep_within(response.row(r).dot(followable.smallest), response.row(r).dot(along), low, high);
    }
    d = followable.smallest + t * along;
  }
  for (int c = 0; c < hips.size; ++c) {
    double low, high;
    allowed(hips.index[c], 1.0, low, high);
    step[hips.index[c]] = std::clamp(d[c], low, high);  // the carriers' own limits come last: always kept
    d[c] = step[hips.index[c]];
  }
  // The leg's own first-order answer: where its Newton iteration starts.
  const JointStep predicted = response * d;
  for (int r = 0; r < legs.size; ++r) step[legs.index[r]] = predicted[r];
  return fitted;
}

HoldResult restore_hold(const Model& model, Data& data, const HoldModel& hold, const HoldError& before,
                        const std::vector<char>& locked, const Eigen::VectorXd& q_before, double period) {
  if (hold.leg.empty() || hold.leg.size() > kMaxLegJoints) return {};
  const FreeJoints legs = free_joints(hold.leg, locked);
  const bool exact = legs.size >= 6;
  const int first = hold.leg.front(), last = model.joints[first].subtree_end;
  bool settled = legs.size == 0;
  for (int iteration = 0;; ++iteration) {
    const Twist e = foot_twist(model, data, hold);
    const HoldError error = error_of(e);
    if (error.position < kPositionTolerance && error.rotation < kRotationTolerance)
      return judge(model, data, hold, q_before, period);
    if (iteration == kMaxIterations || settled)
      return !exact && within_slack(error, before) ? judge(model, data, hold, q_before, period) : HoldResult{};
    const FootJacobian jac = foot_jacobian(model, data, hold, legs);
    const JointStep dq = legs.size == 6 ? JointStep(pseudo_inverse_times(Eigen::Matrix<double, 6, 6>(jac), e))
                                        : JointStep(pseudo_inverse_times(jac, e));
    for (int c = 0; c < legs.size; ++c) move_joint(model, data, legs.index[c], dq[c]);
    forward_kinematics(model, data, first, last);
    settled = !exact && dq.lpNorm<Eigen::Infinity>() < kSettled;
  }
}

namespace {

void save(const Data& data, HoldsData& hd) {
  hd.q_before = data.q;
  hd.cos_before = data.cos_q;
  hd.sin_before = data.sin_q;
}

void restore(Data& data, const HoldsData& hd) {
  data.q = hd.q_before;
  data.cos_q = hd.cos_before;
  data.sin_q = hd.sin_before;
}

// Moves every joint by its step from the saved configuration and lets the legs follow. On
// failure the saved configuration is back, and the answer says why.
HoldResult try_steps(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                     Data& data, const HoldsData& hd, const Eigen::VectorXd& step) {
  restore(data, hd);
  for (int i = 0; i < model.size(); ++i)
    if (step[i] != 0) move_joint(model, data, i, step[i]);
  forward_kinematics(model, data);
  HoldResult all{true, true, 0.0};
  for (std::size_t k = 0; k < holds.feet.size(); ++k) {
    const HoldResult r = restore_hold(model, data, holds.feet[k], hd.errors[k], locked, hd.q_before, period);
    all = {all.converged && r.converged, all.within_range && r.within_range, std::max(all.speed_ratio, r.speed_ratio)};
    if (!r.converged || !r.within_range) break;
  }
  if (all.ok()) return all;
  restore(data, hd);
  forward_kinematics(model, data);
  return all;
}

// Where the first order let a leg joint reach its limit, the second order takes it past, and the
// exact closure fails. The same step of the carriers and the legs, halved up to kShortenings times,
// keeps its direction and usually fits; the other joints keep theirs. Going straight to the carriers one at a time (below) reshaped the step, the next
// cycle's whole step fitted again, and the leg joints at their limits went back and forth every
// other cycle: on the floor target LLEG_JOINT1 and LLEG_JOINT4 reversed 33 and 35 times in 3.3 s,
// 53 and 55 times with the elbow locked.
bool shortened_step_follows(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                            Data& data, HoldsData& hd, Eigen::VectorXd& step) {
  constexpr int kShortenings = 3;
  hd.wanted = step;
  double share = 1;
  for (int k = 0; k < kShortenings; ++k) {
    share *= 0.5;
    for (int i = 0; i < model.size(); ++i)
      step[i] = holds.carries_hips[i] || holds.held[i] ? share * hd.wanted[i] : hd.wanted[i];
    if (try_steps(model, holds, locked, period, data, hd, step).ok()) return true;
  }
  step = hd.wanted;
  return false;
}

// Not even a short step follows: the hip carriers take their steps one at a time, each kept only
// if the legs can follow it together with those kept before; the legs start their closure from
// where they stand.
void carriers_one_at_a_time(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                            Data& data, HoldsData& hd, Eigen::VectorXd& step) {
  for (int i = 0; i < model.size(); ++i)
    if (holds.held[i]) step[i] = 0;
  hd.wanted = step;
  for (int i = 0; i < model.size(); ++i)
    if (holds.carries_hips[i]) step[i] = 0;
  for (int i = 0; i < model.size(); ++i) {
    if (!holds.carries_hips[i] || hd.wanted[i] == 0) continue;
    step[i] = hd.wanted[i];
    if (!try_steps(model, holds, locked, period, data, hd, step).ok()) step[i] = 0;
  }
  try_steps(model, holds, locked, period, data, hd, step);
}

}  // namespace

void step_holding_feet(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                       Data& data, HoldsData& hd, Eigen::VectorXd& step) {
  save(data, hd);
  hd.vetoed = false;
  for (const HoldModel& foot : holds.feet) hd.vetoed = fit_hip_step(model, data, foot, locked, period, step) || hd.vetoed;
  if (!try_steps(model, holds, locked, period, data, hd, step).ok()) {
    hd.vetoed = true;
    if (!shortened_step_follows(model, holds, locked, period, data, hd, step))
      carriers_one_at_a_time(model, holds, locked, period, data, hd, step);
  }
  step = data.q - hd.q_before;
}

}  // namespace jointly
