// The reachability oracle: can the hand reach a target at all, with these joints locked, the feet
// where they stand and the robot balanced? It is the yardstick the controller is measured
// against, NOT the controller: it is centralised (one optimiser over every free joint at once,
// reading a global Jacobian), static (a posture, not a motion; no speed limits) and it may take
// many starts. The agents never see it.
//
// It solves, with NLopt's SLSQP from several starts (the start posture, perturbations of it, random
// postures within the limits, all drawn from a fixed seed),
//   min |P_hand(q) - P_target|^2 over the free joints, within their limits,
//   subject to: every sole but the root one keeps its position and orientation (the root sole is
//   the fixed base of the tree), and the COM floor projection lies inside the support polygon at
//   least `support_margin` from every edge (D1 >= margin).
// Locked joints keep their start values: they are not variables. A solution counts only once
// check_posture() (the forward kinematics the tests trust) confirms it.
#pragma once

#include <jointly/robots/robot.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

namespace jointly {

struct OracleOptions {
  double tolerance = 0.01;        // m: reachable when the verified hand is this close to the target
  double support_margin = 0.01;   // m: D1 of the verified COM projection at least this
  double foot_tolerance = 1e-6;   // m and rad: the held soles of the verified posture
  int perturbed_starts = 4;       // starts near the start posture
  double perturbation = 0.3;      // rad (or m): standard deviation of those perturbations
  int random_starts = 8;          // starts uniform within the joint limits
  int max_evaluations = 500;      // per start
  std::uint64_t seed = 1;
};

// How a posture measures up, from the forward kinematics alone.
struct PostureCheck {
  double hand_distance = std::numeric_limits<double>::infinity();  // m
  double foot_position = 0;   // m: worst held sole, from where it stood in the start posture
  double foot_rotation = 0;   // rad: the same for its orientation
  double support_margin = 0;  // m: D1 of the COM floor projection (negative outside)
  bool within_limits = false;
  bool locked_kept = false;   // every locked joint exactly at its start value

  // Every constraint kept (the hand aside).
  bool feasible(const OracleOptions& options) const;
  bool reaches(const OracleOptions& options) const { return feasible(options) && hand_distance <= options.tolerance; }
};

enum class StartKind { start_posture, perturbed, random };
std::string_view start_kind_name(StartKind kind);

struct Reachability {
  bool reachable = false;
  Eigen::VectorXd posture;  // the best feasible posture found (verified); the start posture if none better
  PostureCheck check;       // of that posture
  int start = 0;            // the start it came from (0: the start posture itself)
  StartKind start_kind = StartKind::start_posture;
  int starts_tried = 0;
  long evaluations = 0;     // of the objective, over all starts
};

// Checks posture q of `robot` standing in q0 (the support polygon and held soles of q0) against a
// target, with `locked` joints that must be at their q0 values.
PostureCheck check_posture(const Robot& robot, const Eigen::VectorXd& q0, const std::vector<int>& locked,
                           const Eigen::VectorXd& q, const Vec3& target);

// Stops at the first start whose verified posture reaches the target; otherwise returns the
// closest feasible posture found (reachable = false: "unknown", since a local method proves
// nothing about the targets it misses).
Reachability certify_reachable(const Robot& robot, const Eigen::VectorXd& q0, const std::vector<int>& locked,
                               const Vec3& target, const OracleOptions& options = {});

}  // namespace jointly
