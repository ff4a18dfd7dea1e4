#include <jointly/fitness/reachability.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

namespace jointly {
namespace {

// What the start posture fixes: where the held soles stand and the support polygon.
struct HeldSole {
  const Sole* sole;
  int body;
  Frame world_pose;
};

struct Edge {  // the polygon's edge as a half-plane: inward normal . p >= offset inside
  Vec2 normal;
  double offset;
};

struct Stance {
  std::vector<HeldSole> soles;
  SupportPolygon polygon;
  std::vector<Edge> edges;
};

Stance stance_of(const Robot& robot, const Eigen::VectorXd& q0) {
  const Model& model = robot.model;
  Data data = make_data(model);
  set_configuration(model, data, q0);
  forward_kinematics(model, data);
  Stance s;
  // The root sole is the fixed base of the tree, and so is any sole on the root body.
  for (std::size_t k = 1; k < robot.soles.size(); ++k) {
    const int body = model.find_link(robot.soles[k].link)->body;
    if (body >= 0) s.soles.push_back({&robot.soles[k], body, sole_frame(robot, data, robot.soles[k])});
  }
  s.polygon = stance_controller(robot, q0, robot.default_gains).support;
  const auto& v = s.polygon.vertices;  // counter-clockwise: the inside is on the left of each edge
  for (std::size_t i = 0; i < v.size() && !s.polygon.empty(); ++i) {
    const Vec2 along = (v[(i + 1) % v.size()] - v[i]).normalized();
    const Vec2 normal(-along.y(), along.x());
    s.edges.push_back({normal, normal.dot(v[i])});
  }
  return s;
}

// Twice the skew part of a rotation, as a vector: 2 sin(angle) axis.
Vec3 skew_vector(const Mat3& r) { return {r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)}; }

// The optimisation problem over the free joints. NLopt asks for the objective and the constraints
// at the same x one after another; the frames are recomputed only when x changes.
struct Problem {
  Problem(const Robot& robot, const Eigen::VectorXd& q0, const std::vector<char>& locked, const Vec3& target,
          const Stance& stance, double margin)
      : robot(robot), model(robot.model), target(target), stance(stance), margin(margin), q(q0),
        data(make_data(model)), subtree_mass(model.size()), subtree_moment(model.size()) {
    for (int i = 0; i < model.size(); ++i)
      if (!locked[i]) free.push_back(i);
  }

  const Robot& robot;
  const Model& model;
  Vec3 target;
  const Stance& stance;
  double margin;
  Eigen::VectorXd q;  // locked joints keep their start values here
  std::vector<int> free;
  Data data;
  std::vector<double> current;  // the x of data's frames
  Eigen::VectorXd subtree_mass;
  std::vector<Vec3> subtree_moment;
  long evaluations = 0;

  int variables() const { return static_cast<int>(free.size()); }

  void update(const double* x) {
    if (!current.empty() && std::equal(current.begin(), current.end(), x)) return;
    current.assign(x, x + free.size());
    for (int c = 0; c < variables(); ++c) q[free[c]] = x[c];
    set_configuration(model, data, q);
    forward_kinematics(model, data);
  }

  // d(world point p on `body`)/dq_j, linear part; zero if joint j does not carry the body.
  Vec3 point_column(int j, int body, const Vec3& p) const {
    if (body < j || body >= model.joints[j].subtree_end) return Vec3::Zero();
    const Frame& f = data.world_from_body[j];
    const Vec3 w = f.rotation * model.joints[j].axis;
    return model.joints[j].type == JointType::revolute ? Vec3(w.cross(p - f.translation)) : w;
  }
  Vec3 angular_column(int j, int body) const {
    if (body < j || body >= model.joints[j].subtree_end || model.joints[j].type != JointType::revolute)
      return Vec3::Zero();
    return data.world_from_body[j].rotation * model.joints[j].axis;
  }

  double objective(const double* x, double* grad) {
    update(x);
    ++evaluations;
    const Vec3 hand = world_point(model, data, robot.hand);
    const Vec3 e = hand - target;
    if (grad)
      for (int c = 0; c < variables(); ++c) grad[c] = 2 * e.dot(point_column(free[c], robot.hand.body, hand));
    return e.squaredNorm();
  }

  // Per held sole: its position error, then the skew part of R R0^T (the angle to first order).
  // Rotating the sole by d gives d(skew part) = (tr(E) I - E) d / 2 with E = R R0^T.
  void feet(const double* x, double* result, double* grad) {
    update(x);
    const int n = variables();
    for (std::size_t s = 0; s < stance.soles.size(); ++s) {
      const HeldSole& held = stance.soles[s];
      const Frame sole = sole_frame(robot, data, *held.sole);
      const Mat3 e = sole.rotation * held.world_pose.rotation.transpose();
      Eigen::Map<Vec3>(result + 6 * s) = sole.translation - held.world_pose.translation;
      Eigen::Map<Vec3>(result + 6 * s + 3) = 0.5 * skew_vector(e);
      if (!grad) continue;
      const Mat3 rotation_rate = 0.5 * (e.trace() * Mat3::Identity() - e);
      for (int c = 0; c < n; ++c) {
        const Vec3 linear = point_column(free[c], held.body, sole.translation);
        const Vec3 angular = rotation_rate * angular_column(free[c], held.body);
        for (int r = 0; r < 3; ++r) {
          grad[(6 * s + r) * n + c] = linear[r];
          grad[(6 * s + 3 + r) * n + c] = angular[r];
        }
      }
    }
  }

  // Per edge: margin - (distance of the COM projection inside the edge's line) <= 0. The COM
  // Jacobian column of joint j is w x (first moment of its subtree - subtree mass o_j) / M.
  void balance(const double* x, double* result, double* grad) {
    update(x);
    const Vec3 com = center_of_mass(model, data);
    for (std::size_t e = 0; e < stance.edges.size(); ++e)
      result[e] = margin - (stance.edges[e].normal.dot(com.head<2>()) - stance.edges[e].offset);
    if (!grad) return;
    for (int i = model.size() - 1; i >= 0; --i) {
      subtree_mass[i] = model.bodies[i].mass;
      subtree_moment[i] = model.bodies[i].mass * data.world_from_body[i].act(model.bodies[i].com);
      for (int child = i + 1; child < model.joints[i].subtree_end; child = model.joints[child].subtree_end) {
        subtree_mass[i] += subtree_mass[child];
        subtree_moment[i] += subtree_moment[child];
      }
    }
    const double total = model.total_mass();
    const int n = variables();
    for (int c = 0; c < n; ++c) {
      const int j = free[c];
      const Frame& f = data.world_from_body[j];
      const Vec3 w = f.rotation * model.joints[j].axis;
      const Vec3 column = (model.joints[j].type == JointType::revolute
                               ? Vec3(w.cross(subtree_moment[j] - subtree_mass[j] * f.translation))
                               : Vec3(subtree_mass[j] * w)) / total;
      for (std::size_t e = 0; e < stance.edges.size(); ++e)
        grad[e * n + c] = -stance.edges[e].normal.dot(column.head<2>());
    }
  }

  // Gauss-Newton on the soles' equations over every free joint (least change), so that the
  // optimiser's answer holds the feet to round-off rather than to its constraint tolerance.
  void polish_feet(std::vector<double>& x, const std::vector<double>& lower, const std::vector<double>& upper) {
    const int m = 6 * static_cast<int>(stance.soles.size()), n = variables();
    if (m == 0) return;
    Eigen::VectorXd h(m);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(m, n);
    for (int iteration = 0; iteration < 10; ++iteration) {
      feet(x.data(), h.data(), jac.data());
      if (h.lpNorm<Eigen::Infinity>() < 1e-12) return;
      Eigen::MatrixXd normal = jac * jac.transpose();
      normal.diagonal().array() += 1e-12;
      const Eigen::VectorXd dx = -(jac.transpose() * normal.llt().solve(h));
      for (int c = 0; c < n; ++c) x[c] = std::clamp(x[c] + dx[c], lower[c], upper[c]);
    }
  }
};

double objective(unsigned, const double* x, double* grad, void* data) {
  return static_cast<Problem*>(data)->objective(x, grad);
}
void feet_constraint(unsigned, double* result, unsigned, const double* x, double* grad, void* data) {
  static_cast<Problem*>(data)->feet(x, result, grad);
}
void balance_constraint(unsigned, double* result, unsigned, const double* x, double* grad, void* data) {
  static_cast<Problem*>(data)->balance(x, result, grad);
}

struct Start {
  StartKind kind;
  Eigen::VectorXd q;
};

// Every start drawn before the first optimisation, from the seed alone.
std::vector<Start> starts(const Model& model, const Eigen::VectorXd& q0, const std::vector<char>& locked,
                          const OracleOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::vector<Start> s{{StartKind::start_posture, q0}};
  auto draw = [&](StartKind kind) {
    Eigen::VectorXd q = q0;
    for (int i = 0; i < model.size(); ++i) {
      if (locked[i]) continue;
      const JointModel& j = model.joints[i];
      const double lo = std::max(j.lower, -std::numbers::pi), hi = std::min(j.upper, std::numbers::pi);
      const double v = kind == StartKind::perturbed
                           ? q0[i] + std::normal_distribution<double>(0.0, options.perturbation)(rng)
                           : std::uniform_real_distribution<double>(lo, hi)(rng);
      q[i] = std::clamp(v, lo, hi);
    }
    s.push_back({kind, q});
  };
  for (int k = 0; k < options.perturbed_starts; ++k) draw(StartKind::perturbed);
  for (int k = 0; k < options.random_starts; ++k) draw(StartKind::random);
  return s;
}

std::vector<char> mask_of(const Model& model, const std::vector<int>& joints) {
  std::vector<char> mask(model.size(), 0);
  for (int j : joints) mask.at(j) = 1;
  return mask;
}

}  // namespace

bool PostureCheck::feasible(const OracleOptions& options) const {
  return within_limits && locked_kept && foot_position <= options.foot_tolerance &&
         foot_rotation <= options.foot_tolerance && support_margin >= options.support_margin;
}

std::string_view start_kind_name(StartKind kind) {
  switch (kind) {
    case StartKind::start_posture: return "start_posture";
    case StartKind::perturbed: return "perturbed";
    case StartKind::random: return "random";
  }
  return "unknown";
}

PostureCheck check_posture(const Robot& robot, const Eigen::VectorXd& q0, const std::vector<int>& locked,
                           const Eigen::VectorXd& q, const Vec3& target) {
  const Model& model = robot.model;
  const Stance stance = stance_of(robot, q0);
  Data data = make_data(model);
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  PostureCheck c;
  c.hand_distance = (world_point(model, data, robot.hand) - target).norm();
  for (const HeldSole& held : stance.soles) {
    const Frame sole = sole_frame(robot, data, *held.sole);
    c.foot_position = std::max(c.foot_position, (sole.translation - held.world_pose.translation).norm());
    const Eigen::AngleAxisd turn(Mat3(sole.rotation * held.world_pose.rotation.transpose()));
    c.foot_rotation = std::max(c.foot_rotation, std::abs(turn.angle()));
  }
  c.support_margin = stance.polygon.empty() ? std::numeric_limits<double>::infinity()
                                             : support_geometry(stance.polygon, center_of_mass(model, data).head<2>()).edge_distance;
  c.within_limits = true;
  for (int i = 0; i < model.size(); ++i)
    c.within_limits = c.within_limits && q[i] >= model.joints[i].lower && q[i] <= model.joints[i].upper;
  c.locked_kept = std::all_of(locked.begin(), locked.end(), [&](int j) { return q[j] == q0[j]; });
  return c;
}

Reachability certify_reachable(const Robot& robot, const Eigen::VectorXd& q0, const std::vector<int>& locked,
                               const Vec3& target, const OracleOptions& options) {
  const Model& model = robot.model;
  const Stance stance = stance_of(robot, q0);
  const std::vector<char> locked_mask = mask_of(model, locked);
  // A little more margin for the optimiser than the check demands: its constraints hold to
  // their tolerance, and the feet's polish moves the COM by as much.
  Problem problem(robot, q0, locked_mask, target, stance, options.support_margin + 1e-6);
  const int n = problem.variables();

  Reachability best;
  best.posture = q0;
  best.check = check_posture(robot, q0, locked, q0, target);
  best.reachable = best.check.reaches(options);
  if (best.reachable || n == 0) return best;
  bool have_feasible = best.check.feasible(options);

  std::vector<double> lower(n), upper(n);
  for (int c = 0; c < n; ++c) {
    lower[c] = model.joints[problem.free[c]].lower;
    upper[c] = model.joints[problem.free[c]].upper;
  }
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(NLOPT_LD_SLSQP, n), nlopt_destroy);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_min_objective(opt.get(), objective, &problem);
  const std::vector<double> feet_tolerance(6 * stance.soles.size(), 1e-10), edge_tolerance(stance.edges.size(), 1e-10);
  if (!stance.soles.empty())
    nlopt_add_equality_mconstraint(opt.get(), feet_tolerance.size(), feet_constraint, &problem, feet_tolerance.data());
  if (!stance.edges.empty())
    nlopt_add_inequality_mconstraint(opt.get(), edge_tolerance.size(), balance_constraint, &problem, edge_tolerance.data());
  nlopt_set_stopval(opt.get(), std::pow(0.1 * options.tolerance, 2));  // the check wants the hand within tolerance
  nlopt_set_xtol_rel(opt.get(), 1e-10);
  nlopt_set_maxeval(opt.get(), options.max_evaluations);

  const std::vector<Start> all = starts(model, q0, locked_mask, options);
  std::vector<double> x(n);
  for (std::size_t s = 0; s < all.size(); ++s) {
    for (int c = 0; c < n; ++c) x[c] = all[s].q[problem.free[c]];
    double f = 0;
    nlopt_optimize(opt.get(), x.data(), &f);  // any stop is fine: the check below decides
    problem.polish_feet(x, lower, upper);
    Eigen::VectorXd q = q0;
    for (int c = 0; c < n; ++c) q[problem.free[c]] = x[c];
    const PostureCheck check = check_posture(robot, q0, locked, q, target);
    best.starts_tried = static_cast<int>(s) + 1;
    if (check.feasible(options) && (!have_feasible || check.hand_distance < best.check.hand_distance)) {
      have_feasible = true;
      best.posture = q;
      best.check = check;
      best.start = static_cast<int>(s);
      best.start_kind = all[s].kind;
    }
    if (check.reaches(options)) {
      best.reachable = true;
      break;
    }
  }
  best.evaluations = problem.evaluations;
  return best;
}

}  // namespace jointly
