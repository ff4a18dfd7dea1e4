// The agents' third objective: keeping every body clear of the obstacles and of the robot's other
// bodies, inside the distributed architecture.
//
// Each body's shapes are in its own frame (collision.hpp). In a cycle, once the forward sweep has
// put every body in the world:
//  1. every shape near an obstacle, and every self-collision pair, gets a repulsion: a force
//     f = (d_influence - d) n at its witness point p, where d is the clearance and n the direction
//     that increases it (a pair's two bodies get f and -f at their own witness points). A pair
//     whose bounding spheres (collision.hpp) are further apart than d_influence cannot repel and
//     is not measured exactly (the cull): on the benchmark's reach to the floor, 4 of HRP-2's 92
//     self pairs a cycle are left to measure. The pairs are visited in the same order either way, so the sums
//     below are the same bit for bit with and without it;
//  2. the backward sweep hands each parent, besides mass and first moment (agents.hpp), the
//     subtree's total force and moment about the world origin, Sum f and Sum p x f, in world
//     coordinates (the frame the witness points live in), and the smallest clearance in it;
//  3. agent i's derivative of the clearance objective E = Sum 1/2 (d_influence - d)^2 over the
//     pairs within d_influence is -a_i . (Sum p x f - o_i x Sum f) for a revolute joint (a_i its
//     world axis, o_i its world origin) and -a_i . Sum f for a prismatic one: from its own frame
//     and its subtree's message only. For a self-collision pair, f and -f act along the line of
//     their witness points, so an agent that carries both bodies gets nothing from the pair.
//
// The blend (controller.hpp's step): balance keeps its share 1 - beta (beta, the target's share:
// controller.cpp's target_share), and the clearance takes the part lambda of the target's share
// beta, or of lambda where that is larger:
//     dq_i = -beta (1 - lambda) alpha_target,i dE_target/dq_i - (1 - beta) alpha_com,i dE_com/dq_i
//            - max(beta, lambda) lambda alpha_clearance dE/dq_i,
// (the agent's own damping, controller.hpp, scales the target and clearance parts together),
// lambda = smoothstep((d_influence - d_min) / (d_influence - d_safe)) in [0, 1], from the smallest
// clearance d_min (shared by the root like gamma): 0 while every body is further than d_influence
// from everything (the old controller, bit for bit), 1 once d_min is below d_safe, which is
// before contact. lambda is continuous in d_min (and d_min in q), so the blend does not switch.
// The max keeps two bodies from meeting near the support edge: with beta alone, an obstacles
// champion's COM 5 mm from the edge (beta 0.03) left the clearance 3 % of its pull, and the
// balance part drove the left forearm into the waist (a held-out task ended `collided`). The
// speed share (controller.hpp) still keeps the COM inside, to first order.
#pragma once

#include <jointly/core/collision.hpp>
#include <jointly/core/model.hpp>

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace jointly {

// A shape on a body of a model, in the body frame; `link` names where it came from.
struct BodyShape {
  int body = -1;  // -1: the root body
  std::string link;
  Shape shape;
  bool on_floor = false;  // the body of a sole: half-space obstacles (the floor) do not count for it
};

struct CollisionModel {
  std::vector<BodyShape> shapes;
  std::vector<std::array<int, 2>> self_pairs;  // indices into shapes

  bool empty() const { return shapes.empty(); }
};

// The shape pairs that may collide: on different bodies that are not adjacent (no body with a
// shape between them on the tree: a hip or an ankle of several axes is a chain of bodies without
// shapes, and what it joins touches there), whose shapes are apart in the reference posture
// (`reference`: frames current), and whose bodies are not one of `excluded`.
std::vector<std::array<int, 2>> self_collision_pairs(const Model& model, const Data& reference,
                                                     const std::vector<BodyShape>& shapes,
                                                     const std::vector<std::array<int, 2>>& excluded);

struct ClearanceOptions {
  // false: the self-collision pairs are neither measured nor avoided. Off unless asked for (reach
  // by default, a run config's "self_collision", compare's --self-collision): with it, targets
  // within a few centimetres of the body (by the toes, between the knees) stall short where they
  // were reached before, and runs and comparisons made before it would read differently.
  bool self_collision = false;
  bool avoid = true;           // false: clearances are measured, not acted on (the straight reach)
  double influence = 0.06;  // m: a pair nearer than this repels
  double safe = 0.015;      // m: below it the clearance takes the whole of the target's share
  double gain = 2.0;        // alpha_clearance, the same for every agent (rad / m^2)
  // true: a pair whose bounding spheres are certainly further apart than `influence` is not
  // measured exactly (see ClearanceData for what its smallest clearance then records). false:
  // every pair exactly, every cycle. Either way the same lambda and gradient, bit for bit.
  bool cull = true;
};

// Everything the clearance objective writes in a cycle, sized once (make_clearance_data).
struct ClearanceData {
  std::vector<Shape> obstacles;     // world frame; set for an episode
  std::vector<Shape> world_shapes;  // the robot's shapes in the world, this cycle
  std::vector<BoundingSphere> shape_bounds, obstacle_bounds;  // theirs and the obstacles', this cycle
  std::vector<Vec3> force, moment;  // per body: its subtree's Sum f and Sum p x f (world)
  Eigen::VectorXd gradient;         // dE/dq_i
  // The smallest clearances, m: to an obstacle, and between the robot's own bodies. Exact whenever
  // below the influence distance (every pair that can be that near is measured exactly). With the
  // cull, a value at or beyond the influence distance is a lower bound of the true one, and not
  // below the influence distance: a culled pair counts with its bounding spheres' bound. With
  // `cull` off, exact everywhere. Infinite when nothing was measured.
  double min_obstacle = std::numeric_limits<double>::infinity();
  double min_self = std::numeric_limits<double>::infinity();
  double priority = 0;              // lambda
};

// Sized for the model's bodies; the world shapes are sized by the first sense_clearance().
ClearanceData make_clearance_data(const Model& model);

// Steps 1 to 3 above, for the current frames: the smallest clearances, lambda and every agent's
// gradient. Without shapes, or with nothing to keep clear of, lambda and the gradient are 0.
void sense_clearance(const Model& model, const CollisionModel& collision, const ClearanceOptions& options,
                     const Data& data, ClearanceData& clearance);

// lambda for the smallest clearance d_min.
double clearance_priority(const ClearanceOptions& options, double min_clearance);

// The oracle the agents' gradients are checked against: E = Sum 1/2 (d_influence - d)^2 over the
// pairs within d_influence, computed from scratch with proximity() (forward kinematics current).
double clearance_energy(const Model& model, const CollisionModel& collision, const ClearanceOptions& options,
                        const std::vector<Shape>& obstacles, const Data& data);

}  // namespace jointly
