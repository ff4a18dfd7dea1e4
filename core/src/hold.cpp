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
// The leg's work is sized at compile time where it can be: a leg of six free joints whose hip is
// carried by at most six free joints (HRP-2's) gets 6 x 6 matrices that Eigen unrolls, with a zero
// column for each locked carrier; any other leg gets storage for up to kMaxLegJoints columns.
// Neither allocates.
constexpr int kLegMax(int size) { return size == Eigen::Dynamic ? kMaxLegJoints : size; }
template <int Cols>
using FootJacobian = Eigen::Matrix<double, 6, Cols, Eigen::ColMajor, 6, kLegMax(Cols)>;
template <int Size>
using JointStep = Eigen::Matrix<double, Size, 1, Eigen::ColMajor, kLegMax(Size), 1>;
template <int Rows, int Cols>
using LegResponse = Eigen::Matrix<double, Rows, Cols, Eigen::ColMajor, kLegMax(Rows), kLegMax(Cols)>;
// At most six foot-motion directions are out of a leg's reach.
using BlockedRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxLegJoints>;
using BlockedValues = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
using BlockedGram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
constexpr int kFixed = 6;  // the compile-time size of a six-joint leg's work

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

// How the foot moves per unit motion of each joint in `joints` (world frame: linear, angular);
// with a fixed number of columns, those past the joints are zero.
template <int Cols>
FootJacobian<Cols> foot_jacobian(const Model& model, const Data& data, const HoldModel& hold, const FreeJoints& joints) {
  const Vec3 foot = (world_frame(model, data, hold.body) * hold.sole_offset).translation;
  FootJacobian<Cols> jac = FootJacobian<Cols>::Zero(6, Cols == Eigen::Dynamic ? joints.size : Cols);
  for (int c = 0; c < joints.size; ++c) {
    const int j = joints.index[c];
    const Frame& f = data.world_from_body[j];
    const Vec3 w = world_axis(model.joints[j], f.rotation);
    if (model.joints[j].type == JointType::revolute)
      jac.col(c) << w.cross(foot - f.translation), w;
    else
      jac.col(c) << w, Vec3::Zero();
  }
  return jac;
}

// Whether joint j is the knee of a leg in closed form: the joint whose approach to its stretch
// is bounded too (approach_reach).
bool is_closed_form_knee(const HoldModel& hold, int j) { return hold.closed_form.applies && j == hold.leg[3]; }

// How far leg joint j at angle q may move in a cycle towards its lower and its upper side: its
// approach reach (hold.hpp, kApproachRate).
struct ApproachReach {
  double down = 0, up = 0;  // rad, >= 0
};

ApproachReach approach_reach(const Model& model, const HoldModel& hold, int j, double q) {
  auto reach = [](double distance, double nearest) { return kApproachRate * std::max(0.0, distance - nearest); };
  const JointModel& joint = model.joints[j];
  ApproachReach r{reach(q - joint.lower, kLimitNearest), reach(joint.upper - q, kLimitNearest)};
  if (is_closed_form_knee(hold, j)) {
    const ClosedFormLeg& closed = hold.closed_form;
    double& towards_stretch = closed.knee_bend > 0 ? r.down : r.up;
    towards_stretch = std::min(towards_stretch, reach(closed.knee_bend * (q - closed.knee_stretched), kKneeNearest));
  }
  return r;
}

// The exact closure may take a leg joint towards a limit or the stretch by this much more than the
// veto's first order allowed: a tenth of the smallest step the chatter metric counts.
constexpr double kApproachSlack = 1e-5;  // rad

HoldResult judge(const Model& model, const Data& data, const HoldModel& hold, const Eigen::VectorXd& q_before,
                 double period) {
  HoldResult r{true, true, 0.0};
  for (int j : hold.leg) {
    const JointModel& joint = model.joints[j];
    const double q = data.q[j], motion = q - q_before[j];
    r.within_range = r.within_range && q >= joint.lower && q <= joint.upper;
    const ApproachReach approach = approach_reach(model, hold, j, q_before[j]);
    const double towards = motion < 0 ? approach.down : approach.up;
    const double allowed = std::min(joint.max_speed * period, towards + kApproachSlack);
    r.speed_ratio = std::max(r.speed_ratio, std::abs(motion) / allowed);
  }
  return r;
}

// J^+ rhs by damped least squares: J^T (J J^T + lambda I)^-1 rhs when the leg has six joints or
// more (the Newton step where J is regular, still defined where it is not), (J^T J + lambda I)^-1
// J^T rhs when it has fewer (the least-squares step: what its joints can do of rhs). Written for
// any J so that the six-joint leg gets fixed-size code.
template <class Jacobian, class Rhs>
auto pseudo_inverse_times(const Jacobian& jac, const Rhs& rhs) {
  using Result = Eigen::Matrix<double, Jacobian::ColsAtCompileTime, Rhs::ColsAtCompileTime, Eigen::ColMajor,
                               Jacobian::MaxColsAtCompileTime, Rhs::MaxColsAtCompileTime>;
  if (jac.cols() >= 6) {
    Eigen::Matrix<double, 6, 6> normal;
    normal.noalias() = jac * jac.transpose();
    normal.diagonal().array() += kDamping;
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(normal);
    // Column by column: Eigen unrolls the triangular solves for a fixed-size vector only (a 6 x 6
    // right-hand side took its general blocked path, 4400 instructions a cycle on HRP-2).
    Eigen::Matrix<double, 6, Rhs::ColsAtCompileTime, Eigen::ColMajor, 6, Rhs::MaxColsAtCompileTime> solved(6, rhs.cols());
    for (Eigen::Index c = 0; c < rhs.cols(); ++c) solved.col(c) = llt.solve(rhs.col(c));
    return Result(jac.transpose() * solved);
  }
  LegResponse<Eigen::Dynamic, Eigen::Dynamic> normal = jac.transpose() * jac;
  normal.diagonal().array() += kDamping;
  return Result(normal.llt().solve(jac.transpose() * rhs));
}

// The hip steps d whose foot motion J_hip d the free leg joints can undo, and that take back the
// foot error e where they cannot: A d = b, with the rows of A = N^T J_hip and b = N^T e, where the
// columns of N span the foot motions out of the range of J_leg. No constraint when the leg has six
// free joints or more.
template <int HipCols>
struct FollowableSteps {
  BlockedRows a;
  BlockedValues b;
  BlockedGram gram_inverse;     // (A A^T)^+
  JointStep<HipCols> smallest;  // A^+ b: the smallest such step

  bool constrained() const { return a.rows() > 0; }
  double residual(const JointStep<HipCols>& d) const {
    return constrained() ? (a * d - b).template lpNorm<Eigen::Infinity>() : 0.0;
  }
  // Onto A d = b, as little as it takes.
  void project(JointStep<HipCols>& d) const {
    if (constrained()) d -= a.transpose() * (gram_inverse * (a * d - b));
  }
};

template <int LegCols, int HipCols>
FollowableSteps<HipCols> followable_steps(const FootJacobian<LegCols>& leg, const FootJacobian<HipCols>& hips,
                                          const Twist& e) {
  FollowableSteps<HipCols> f;
  const int blocked = std::max(0, 6 - static_cast<int>(leg.cols()));
  f.a.resize(blocked, hips.cols());
  f.b.resize(blocked);
  f.gram_inverse.resize(blocked, blocked);
  f.smallest = JointStep<HipCols>::Zero(hips.cols());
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

// An angle as its cosine and sine.
using Turn = Vec2;

Turn unit_turn(double c, double s) {
  const double norm = std::sqrt(c * c + s * s);
  return {c / norm, s / norm};
}

// r * rotation about x (or y) by the angle of `t` (columns turned as in forward_kinematics).
Mat3 times_x_rotation(const Mat3& r, const Turn& t) {
  Mat3 out;
  out << r.col(0), t.x() * r.col(1) + t.y() * r.col(2), t.x() * r.col(2) - t.y() * r.col(1);
  return out;
}
Mat3 times_y_rotation(const Mat3& r, const Turn& t) {
  Mat3 out;
  out << t.x() * r.col(0) - t.y() * r.col(2), r.col(1), t.x() * r.col(2) + t.y() * r.col(0);
  return out;
}

// The inverse of the closed-form leg (ClosedFormLeg), joints 0..5 = hip yaw, roll, pitch, knee,
// ankle pitch, roll: their angles for the foot's body at leg.foot_pose, given the frame of the
// leg's parent body, on the branch nearest the current angles (knee bent the way it is, ankle roll
// nearest its angle; the hip's roll has a positive cosine within its limits). Written with H the
// hip point, A the ankle point and F the foot's rotation: F^T (H - A) = -Rx(-q5) Ry(-q4) w with
// w = Ry(-q3) knee + ankle, so the knee sets |H - A|, the ankle turns w onto F^T (H - A), and
// the hip's rotation is what is left of F. False where the foot is out of the leg's reach.
bool closed_form_angles(const Model& model, const Data& data, const HoldModel& hold, std::array<Turn, 6>& turns) {
  const ClosedFormLeg& leg = hold.closed_form;
  const JointModel& hip_yaw = model.joints[hold.leg[0]];
  const Frame& base = world_frame(model, data, hip_yaw.parent);
  const Frame& foot = leg.foot_pose;
  const Vec3 v = foot.rotation.transpose() * (base.act(hip_yaw.placement.translation) - foot.translation);
  // The knee: |w|^2 = |knee|^2 + |ankle|^2 + 2 ankle . Ry(-q3) knee, where with sagittal offsets
  // along one line only the cosine's term is left of the dot product's rotation.
  const Vec3 &k = leg.knee, &a = leg.ankle;
  const double knee_cos = (v.squaredNorm() - k.squaredNorm() - a.squaredNorm() - 2 * k.y() * a.y()) /
                          (2 * (k.x() * a.x() + k.z() * a.z()));
  if (!(std::abs(knee_cos) <= 1)) return false;
  const double knee_sin = std::copysign(std::sqrt(1 - knee_cos * knee_cos), data.sin_q[hold.leg[3]] < 0 ? -1.0 : 1.0);
  turns[3] = unit_turn(knee_cos, knee_sin);
  const Vec3 w(turns[3].x() * k.x() - turns[3].y() * k.z() + a.x(), k.y() + a.y(),
               turns[3].y() * k.x() + turns[3].x() * k.z() + a.z());
  // The ankle roll: (Rx(q5) v).y = -w.y, i.e. cos(q5 + psi) = -w.y / |v_yz| with psi the angle of
  // (v.y, v.z); two roots, the one nearest the current roll.
  const double yz = std::sqrt(v.y() * v.y() + v.z() * v.z());
  const double beta_cos = -w.y() / yz;
  if (!(std::abs(beta_cos) <= 1) || yz == 0) return false;
  const double beta_sin = std::sqrt(1 - beta_cos * beta_cos), psi_cos = v.y() / yz, psi_sin = v.z() / yz;
  const Turn up(beta_cos * psi_cos + beta_sin * psi_sin, beta_sin * psi_cos - beta_cos * psi_sin);
  const Turn down(beta_cos * psi_cos - beta_sin * psi_sin, -beta_sin * psi_cos - beta_cos * psi_sin);
  const Turn roll_now(data.cos_q[hold.leg[5]], data.sin_q[hold.leg[5]]);
  const Turn& roll = up.dot(roll_now) >= down.dot(roll_now) ? up : down;
  turns[5] = unit_turn(roll.x(), roll.y());
  // The ankle pitch turns (w.x, w.z) onto what is left of -v in the sagittal plane.
  const double to_x = -v.x(), to_z = -(turns[5].y() * v.y() + turns[5].x() * v.z());
  turns[4] = unit_turn(w.x() * to_x + w.z() * to_z, w.x() * to_z - w.z() * to_x);
  // The hip: Rz(q0) Rx(q1) Ry(q2) = base^T F Rx(-q5) Ry(-(q3 + q4)).
  const Turn shank(turns[3].x() * turns[4].x() - turns[3].y() * turns[4].y(),
                   turns[3].y() * turns[4].x() + turns[3].x() * turns[4].y());
  const Mat3 hip = times_y_rotation(times_x_rotation(base.rotation.transpose() * foot.rotation,
                                                     Turn(turns[5].x(), -turns[5].y())),
                                    Turn(shank.x(), -shank.y()));
  turns[0] = unit_turn(hip(1, 1), -hip(0, 1));
  turns[1] = unit_turn(std::sqrt(hip(0, 1) * hip(0, 1) + hip(1, 1) * hip(1, 1)), hip(2, 1));
  turns[2] = unit_turn(hip(2, 2), -hip(2, 0));
  return true;
}

// Puts the foot back in closed form and updates the leg's frames; false (and nothing moved) where
// the foot is out of reach.
bool close_in_closed_form(const Model& model, Data& data, const HoldModel& hold) {
  std::array<Turn, 6> turns;
  if (!closed_form_angles(model, data, hold, turns)) return false;
  for (int k = 0; k < 6; ++k) turn_joint(data, hold.leg[k], turns[k].x(), turns[k].y());
  const int first = hold.leg.front();
  forward_kinematics(model, data, first, model.joints[first].subtree_end);
  return true;
}

}  // namespace

ClosedFormLeg closed_form_leg(const Model& model, const std::vector<int>& leg, int body, const Frame& sole_offset,
                              const Frame& world_pose) {
  using Axis = JointModel::AxisKind;
  constexpr Axis kAxes[6] = {Axis::z, Axis::x, Axis::y, Axis::y, Axis::y, Axis::x};
  ClosedFormLeg closed;
  if (leg.size() != 6 || body != leg.back()) return closed;
  for (int k = 0; k < 6; ++k) {
    const JointModel& j = model.joints[leg[k]];
    if (j.type != JointType::revolute || j.axis_kind != kAxes[k] || j.axis_sign != 1 || !j.placement_is_translation ||
        (k > 0 && j.parent != leg[k - 1]))
      return closed;
  }
  auto at_joint_before = [&](int k) { return model.joints[leg[k]].placement.translation.isZero(0); };
  if (!at_joint_before(1) || !at_joint_before(2) || !at_joint_before(5)) return closed;  // the axes meet
  const Vec3 &knee = model.joints[leg[3]].placement.translation, &ankle = model.joints[leg[4]].placement.translation;
  const double along = knee.x() * ankle.x() + knee.z() * ankle.z(), across = knee.z() * ankle.x() - knee.x() * ankle.z();
  if (!(std::abs(across) <= 1e-12 * std::abs(along)) || along == 0) return closed;
  const JointModel& roll = model.joints[leg[1]];
  constexpr double kQuarterTurn = 1.5707963267948966, kHalfTurn = 2 * kQuarterTurn;
  if (!(roll.lower > -kQuarterTurn && roll.upper < kQuarterTurn)) return closed;
  // Nothing else hangs from the leg: its closure is all that moves its frames.
  if (model.joints[leg[0]].subtree_end != leg[0] + 6) return closed;
  // |hip - ankle|^2 grows with along * cos(q_knee): longest at 0 where along > 0, at pi otherwise.
  const double stretched = along > 0 ? 0.0 : kHalfTurn;
  const JointModel& knee_joint = model.joints[leg[3]];
  const double bend = 0.5 * (knee_joint.lower + knee_joint.upper) >= stretched ? 1.0 : -1.0;
  return {true, knee, ankle, world_pose * sole_offset.inverse(), stretched, bend};
}

HoldModel make_hold(const Model& model, std::string link, int body, const Frame& sole_offset,
                    const Frame& world_pose, const BodyPoint& hand) {
  HoldModel hold{std::move(link), {}, {}, body, sole_offset, world_pose, {}};
  if (body < 0) return hold;
  const std::vector<int> hand_path = hand.body < 0 ? std::vector<int>{} : model.path_from_root(hand.body);
  // The hand's path and the foot's share their root side; the rest of the foot's path is the leg.
  for (int j : model.path_from_root(body))
    if (std::find(hand_path.begin(), hand_path.end(), j) == hand_path.end()) hold.leg.push_back(j);
  if (hold.leg.empty()) return hold;
  const int hip = model.joints[hold.leg.front()].parent;
  if (hip >= 0) hold.hips = model.path_from_root(hip);
  hold.closed_form = closed_form_leg(model, hold.leg, body, sole_offset, world_pose);
  return hold;
}

namespace {

// The joints of `flags` that are set, as runs [first, last) of consecutive indices.
std::vector<std::pair<int, int>> runs_of(const std::vector<char>& flags) {
  std::vector<std::pair<int, int>> runs;
  const int n = static_cast<int>(flags.size());
  for (int i = 0; i < n; ++i) {
    if (!flags[i]) continue;
    int end = i + 1;
    while (end < n && flags[end]) ++end;
    runs.emplace_back(i, end);
    i = end;
  }
  return runs;
}

}  // namespace

Holds make_holds(const Model& model, std::vector<HoldModel> feet) {
  Holds h{std::move(feet), std::vector<char>(model.size(), 0), std::vector<char>(model.size(), 0), {}, {}, {}};
  for (const HoldModel& foot : h.feet) {
    if (foot.leg.empty()) throw std::invalid_argument("foot hold '" + foot.link + "' has no leg to hold it");
    for (int j : foot.leg) h.held[j] = 1;
    for (int j : foot.hips) h.carries_hips[j] = 1;
  }
  std::vector<char> other(model.size());
  for (int j = 0; j < model.size(); ++j) other[j] = !h.held[j] && !h.carries_hips[j];
  h.carrier_runs = runs_of(h.carries_hips);
  h.leg_runs = runs_of(h.held);
  h.other_runs = runs_of(other);
  return h;
}

HoldsData make_holds_data(const Model& model) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.size());
  return {{}, {}, zero, zero, zero, zero, false, zero};
}

HoldError hold_error(const Model& model, const Data& data, const HoldModel& hold) {
  return error_of(foot_twist(model, data, hold));
}

void measure_holds(const Model& model, const Data& data, const Holds& holds, HoldsData& hd) {
  hd.errors.resize(holds.feet.size());
  hd.linearizations.resize(holds.feet.size());
  for (std::size_t k = 0; k < holds.feet.size(); ++k) {
    hd.errors[k] = hold_error(model, data, holds.feet[k]);
    hd.linearizations[k].current = false;
  }
}

namespace {

// The leg's wanted motion away from its limits and its stretched knee (-kLegLimitRequest
// dphi/dq_leg, see ask_carriers), and whether any is wanted.
template <int LegCols>
bool motion_off_limits(const Model& model, const Data& data, const HoldModel& hold, const FreeJoints& legs,
                       JointStep<LegCols>& wanted) {
  wanted = JointStep<LegCols>::Zero(legs.size);
  const ClosedFormLeg& closed = hold.closed_form;
  for (int r = 0; r < legs.size; ++r) {
    const JointModel& joint = model.joints[legs.index[r]];
    const double q = data.q[legs.index[r]];
    double off = std::max(0.0, kLegLimitBand - (q - joint.lower)) - std::max(0.0, kLegLimitBand - (joint.upper - q));
    if (is_closed_form_knee(hold, legs.index[r]))
      off += closed.knee_bend * std::max(0.0, kKneeStretchBand - closed.knee_bend * (q - closed.knee_stretched));
    wanted[r] = kLegLimitRequest * off;
  }
  return !wanted.isZero(0);
}

// Whether the leg and its carriers get the fixed-size work (and a kept linearization).
bool fixed_size(const FreeJoints& legs, const FreeJoints& hips) { return legs.size == kFixed && hips.size <= kFixed; }

// The leg's first order, worked out unless it is current.
const LegLinearization& linearize(const Model& model, const Data& data, const HoldModel& hold, const FreeJoints& legs,
                                  const FreeJoints& hips, LegLinearization& linearization) {
  if (linearization.current) return linearization;
  linearization.leg_jacobian = foot_jacobian<kFixed>(model, data, hold, legs);
  linearization.hip_jacobian = foot_jacobian<kFixed>(model, data, hold, hips);
  linearization.response = -pseudo_inverse_times(linearization.leg_jacobian, linearization.hip_jacobian);
  linearization.current = true;
  return linearization;
}

// The gradient step R^T wanted, cut where to first order it would move the leg more than
// kLegRequestShare of the way to the potential's minimum along it: the step t R^T wanted moves the
// leg by t m, m = R R^T wanted, and phi is least at t = off . m / |m|^2, off = wanted /
// kLegLimitRequest the leg's distance into its bands.
template <int LegCols, int HipCols>
void ask_free_carriers(const LegResponse<LegCols, HipCols>& response, const JointStep<LegCols>& wanted,
                       const FreeJoints& hips, Eigen::VectorXd& request) {
  JointStep<HipCols> asked = response.transpose() * wanted;
  const JointStep<LegCols> moved = response * asked;
  const double share = kLegRequestShare * wanted.dot(moved) / kLegLimitRequest, moved2 = moved.squaredNorm();
  if (moved2 > share) asked *= share / moved2;
  for (int c = 0; c < hips.size; ++c) request[hips.index[c]] += asked[c];
}

}  // namespace

void ask_carriers(const Model& model, const Data& data, const Holds& holds, const std::vector<char>& locked,
                  HoldsData& hd) {
  hd.carrier_request.setZero();
  for (std::size_t k = 0; k < holds.feet.size(); ++k) {
    const HoldModel& hold = holds.feet[k];
    if (hold.hips.empty() || hold.leg.size() > kMaxLegJoints || hold.hips.size() > kMaxLegJoints) continue;
    const FreeJoints legs = free_joints(hold.leg, locked), hips = free_joints(hold.hips, locked);
    if (hips.size == 0 || legs.size == 0) continue;
    if (fixed_size(legs, hips)) {
      JointStep<kFixed> wanted;
      if (!motion_off_limits<kFixed>(model, data, hold, legs, wanted)) continue;
      const LegLinearization& linear = linearize(model, data, hold, legs, hips, hd.linearizations[k]);
      ask_free_carriers<kFixed, kFixed>(linear.response, wanted, hips, hd.carrier_request);
    } else {
      JointStep<Eigen::Dynamic> wanted;
      if (!motion_off_limits<Eigen::Dynamic>(model, data, hold, legs, wanted)) continue;
      const LegResponse<Eigen::Dynamic, Eigen::Dynamic> response =
          -pseudo_inverse_times(foot_jacobian<Eigen::Dynamic>(model, data, hold, legs),
                                foot_jacobian<Eigen::Dynamic>(model, data, hold, hips));
      ask_free_carriers<Eigen::Dynamic, Eigen::Dynamic>(response, wanted, hips, hd.carrier_request);
    }
  }
}

namespace {

// fit_hip_step for the free joints `legs` and `hips`, with their matrices sized LegCols and
// HipCols.
template <int LegCols, int HipCols>
bool fit_free_hip_step(const Model& model, const Data& data, const HoldModel& hold, const FreeJoints& legs,
                       const FreeJoints& hips, const FootJacobian<LegCols>& leg_jac, const FootJacobian<HipCols>& hip_jac,
                       const LegResponse<LegCols, HipCols>& response, double period, const CarrierBounds& carriers,
                       Eigen::VectorXd& step) {
  // The foot's error matters only in the directions the leg cannot reach: none with six free joints.
  const Twist error = legs.size < 6 ? foot_twist(model, data, hold) : Twist::Zero();
  const FollowableSteps<HipCols> followable = followable_steps(leg_jac, hip_jac, error);
  JointStep<HipCols> d = JointStep<HipCols>::Zero(hip_jac.cols());
  for (int c = 0; c < hips.size; ++c) d[c] = step[hips.index[c]];
  // Every free joint may move within its position limits, a leg joint within its speed, a hip
  // carrier within what its agent allows itself this cycle (its speed and acceleration limits);
  // zero motion is always allowed. Alternating projections onto these sets (the leg's through R,
  // the carriers' directly) and onto the followable steps until the step fits them all.
  constexpr double kSpeedShare = 0.98, kLimitMargin = 1e-9;  // room for what the first order misses
  auto allowed = [&](int joint_index, double step_low, double step_high, double& low, double& high) {
    const JointModel& joint = model.joints[joint_index];
    const double q = data.q[joint_index];
    low = std::min(0.0, std::max(joint.lower + kLimitMargin - q, step_low));
    high = std::max(0.0, std::min(joint.upper - kLimitMargin - q, step_high));
  };
  auto carrier_allowed = [&](int c, double& low, double& high) {
    const int j = hips.index[c];
    allowed(j, carriers.low[j], carriers.high[j], low, high);
  };
  auto leg_allowed = [&](int r, double& low, double& high) {
    const int j = legs.index[r];
    const double reach = model.joints[j].max_speed * period;
    const ApproachReach approach = approach_reach(model, hold, j, data.q[j]);
    allowed(j, -kSpeedShare * std::min(reach, approach.down), kSpeedShare * std::min(reach, approach.up), low, high);
  };
  constexpr int kSweeps = 8;
  constexpr double kFollowed = 1e-12;  // a residual of A d = b this small is followed
  bool fitted = false, fits = false;
  for (int sweep = 0; sweep < kSweeps && !fits; ++sweep) {
    bool moved = followable.residual(d) > kFollowed;
    followable.project(d);
    for (int c = 0; c < hips.size; ++c) {
      double low, high;
      carrier_allowed(c, low, high);
      moved = moved || d[c] < low || d[c] > high;
      d[c] = std::clamp(d[c], low, high);
    }
    for (int r = 0; r < legs.size; ++r) {
      double low, high;
      leg_allowed(r, low, high);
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
    const JointStep<HipCols> along = d - followable.smallest;
    double t = 1;
    auto keep_within = [&t](double at_start, double slope, double low, double high) {
      if (slope > 0 && at_start + t * slope > high) t = std::max(0.0, (high - at_start) / slope);
      if (slope < 0 && at_start + t * slope < low) t = std::max(0.0, (low - at_start) / slope);
    };
    for (int c = 0; c < hips.size; ++c) {
      double low, high;
      carrier_allowed(c, low, high);
      keep_within(followable.smallest[c], along[c], low, high);
    }
    for (int r = 0; r < legs.size; ++r) {
      double low, high;
      leg_allowed(r, low, high);
      keep_within(response.row(r).dot(followable.smallest), response.row(r).dot(along), low, high);
    }
    d = followable.smallest + t * along;
  }
  for (int c = 0; c < hips.size; ++c) {
    double low, high;
    carrier_allowed(c, low, high);
    step[hips.index[c]] = std::clamp(d[c], low, high);  // the carriers' own limits come last: always kept
    d[c] = step[hips.index[c]];
  }
  // The leg's own first-order answer: where its Newton iteration starts.
  const JointStep<LegCols> predicted = response * d;
  for (int r = 0; r < legs.size; ++r) step[legs.index[r]] = predicted[r];
  return fitted;
}

}  // namespace

bool fit_hip_step(const Model& model, const Data& data, const HoldModel& hold, const std::vector<char>& locked,
                  double period, const CarrierBounds& carriers, LegLinearization& linearization, Eigen::VectorXd& step) {
  if (hold.leg.empty() || hold.hips.empty() || hold.leg.size() > kMaxLegJoints || hold.hips.size() > kMaxLegJoints)
    return false;
  for (int j : hold.leg) step[j] = 0;  // the free leg joints get their predicted answer below
  const FreeJoints legs = free_joints(hold.leg, locked), hips = free_joints(hold.hips, locked);
  if (hips.size == 0) return false;
  if (fixed_size(legs, hips)) {
    const LegLinearization& linear = linearize(model, data, hold, legs, hips, linearization);
    return fit_free_hip_step<kFixed, kFixed>(model, data, hold, legs, hips, linear.leg_jacobian, linear.hip_jacobian,
                                             linear.response, period, carriers, step);
  }
  const FootJacobian<Eigen::Dynamic> leg_jac = foot_jacobian<Eigen::Dynamic>(model, data, hold, legs);
  const FootJacobian<Eigen::Dynamic> hip_jac = foot_jacobian<Eigen::Dynamic>(model, data, hold, hips);
  return fit_free_hip_step<Eigen::Dynamic, Eigen::Dynamic>(model, data, hold, legs, hips, leg_jac, hip_jac,
                                                           -pseudo_inverse_times(leg_jac, hip_jac), period, carriers, step);
}

HoldResult restore_hold(const Model& model, Data& data, const HoldModel& hold, const HoldError& before,
                        const std::vector<char>& locked, const Eigen::VectorXd& q_before, double period) {
  if (hold.leg.empty() || hold.leg.size() > kMaxLegJoints) return {};
  const FreeJoints legs = free_joints(hold.leg, locked);
  const bool exact = legs.size >= 6;
  const int first = hold.leg.front(), last = model.joints[first].subtree_end;
  bool settled = legs.size == 0;
  // The closed form solves what the iteration would converge to; the check below still measures
  // the foot, and should rounding leave it short the iteration takes over from there.
  if (hold.closed_form.applies && legs.size == 6 && !close_in_closed_form(model, data, hold))
    forward_kinematics(model, data, first, last);  // the leg's frames, where the iteration starts
  for (int iteration = 0;; ++iteration) {
    const Twist e = foot_twist(model, data, hold);
    const HoldError error = error_of(e);
    if (error.position < kPositionTolerance && error.rotation < kRotationTolerance)
      return judge(model, data, hold, q_before, period);
    if (iteration == kMaxIterations || settled)
      return !exact && within_slack(error, before) ? judge(model, data, hold, q_before, period) : HoldResult{};
    const JointStep<Eigen::Dynamic> dq =
        legs.size == kFixed ? JointStep<Eigen::Dynamic>(pseudo_inverse_times(foot_jacobian<kFixed>(model, data, hold, legs), e))
                            : JointStep<Eigen::Dynamic>(pseudo_inverse_times(foot_jacobian<Eigen::Dynamic>(model, data, hold, legs), e));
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

// Whether every held leg closes in closed form, with all its joints free.
bool closed_form_for_all(const Holds& holds, const std::vector<char>& locked) {
  for (const HoldModel& foot : holds.feet) {
    if (!foot.closed_form.applies) return false;
    for (int j : foot.leg)
      if (locked[j]) return false;
  }
  return true;
}

// Moves the joints of `runs` by their steps and sweeps their frames (their parents' are current).
void move_runs(const Model& model, const std::vector<std::pair<int, int>>& runs, const Eigen::VectorXd& step,
               Data& data) {
  for (const auto& [first, last] : runs) {
    for (int i = first; i < last; ++i)
      if (step[i] != 0) move_joint(model, data, i, step[i]);
    forward_kinematics(model, data, first, last);
  }
}

// Moves the hip carriers by their steps from the saved configuration, and the legs too when they
// iterate (a closed form needs neither their predicted step nor their frames), and lets the legs
// follow. Nothing else moves: no closure depends on it, and it takes its step once the legs' step
// is settled (finish_step). On failure the saved configuration is back in q and its cosines and
// sines; the closure joints' frames are left as the try made them.
HoldResult try_leg_steps(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                         Data& data, const HoldsData& hd, const Eigen::VectorXd& step) {
  restore(data, hd);
  move_runs(model, holds.carrier_runs, step, data);
  if (!closed_form_for_all(holds, locked)) move_runs(model, holds.leg_runs, step, data);
  HoldResult all{true, true, 0.0};
  for (std::size_t k = 0; k < holds.feet.size(); ++k) {
    const HoldResult r = restore_hold(model, data, holds.feet[k], hd.errors[k], locked, hd.q_before, period);
    all = {all.converged && r.converged, all.within_range && r.within_range, std::max(all.speed_ratio, r.speed_ratio)};
    if (!r.converged || !r.within_range) break;
  }
  if (!all.ok()) restore(data, hd);
  return all;
}

// After a failed try, the hip carriers' and the legs' frames of the saved configuration again.
void sweep_back(const Model& model, const Holds& holds, Data& data) {
  for (const auto& [first, last] : holds.carrier_runs) forward_kinematics(model, data, first, last);
  for (const auto& [first, last] : holds.leg_runs) forward_kinematics(model, data, first, last);
}

// Once the legs' step is settled: the joints outside the closures take theirs (none when the legs
// could follow no step at all, as then nothing moves), and every frame is made current.
void finish_step(const Model& model, const Holds& holds, bool legs_followed, const Eigen::VectorXd& step,
                 Data& data) {
  if (legs_followed)
    move_runs(model, holds.other_runs, step, data);
  else
    sweep_back(model, holds, data);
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
    if (try_leg_steps(model, holds, locked, period, data, hd, step).ok()) return true;
  }
  step = hd.wanted;
  return false;
}

// Not even a short step follows: the hip carriers take their steps one at a time, each kept only
// if the legs can follow it together with those kept before; the legs start their closure from
// where they stand. Whether the legs follow the kept steps (they do when none is kept).
bool carriers_one_at_a_time(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                            Data& data, HoldsData& hd, Eigen::VectorXd& step) {
  for (int i = 0; i < model.size(); ++i)
    if (holds.held[i]) step[i] = 0;
  hd.wanted = step;
  for (int i = 0; i < model.size(); ++i)
    if (holds.carries_hips[i]) step[i] = 0;
  for (int i = 0; i < model.size(); ++i) {
    if (!holds.carries_hips[i] || hd.wanted[i] == 0) continue;
    step[i] = hd.wanted[i];
    if (!try_leg_steps(model, holds, locked, period, data, hd, step).ok()) step[i] = 0;
  }
  return try_leg_steps(model, holds, locked, period, data, hd, step).ok();
}

}  // namespace

void step_holding_feet(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                       const CarrierBounds& carriers, Data& data, HoldsData& hd, Eigen::VectorXd& step) {
  save(data, hd);
  // Legs in closed form first try the agents' step as it is; the veto runs where they cannot
  // follow it, and at once where they vetoed last cycle (then they most likely must again).
  const bool vetoed_before = hd.vetoed;
  hd.vetoed = false;
  const bool try_first = !vetoed_before && closed_form_for_all(holds, locked);
  bool legs_followed = try_first && try_leg_steps(model, holds, locked, period, data, hd, step).ok();
  if (!legs_followed) {
    if (try_first) sweep_back(model, holds, data);  // the veto linearizes where the step starts
    for (std::size_t k = 0; k < holds.feet.size(); ++k)
      hd.vetoed = fit_hip_step(model, data, holds.feet[k], locked, period, carriers, hd.linearizations[k], step) || hd.vetoed;
    legs_followed = try_leg_steps(model, holds, locked, period, data, hd, step).ok();
  }
  if (!legs_followed) {
    hd.vetoed = true;
    legs_followed = shortened_step_follows(model, holds, locked, period, data, hd, step) ||
                    carriers_one_at_a_time(model, holds, locked, period, data, hd, step);
  }
  finish_step(model, holds, legs_followed, step, data);
  step = data.q - hd.q_before;
  for (LegLinearization& linear : hd.linearizations) linear.current = false;  // the configuration moved
}

}  // namespace jointly
