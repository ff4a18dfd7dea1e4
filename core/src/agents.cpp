#include <jointly/core/agents.hpp>

#include <cmath>
#include <limits>

namespace jointly {
namespace {

// Below this, a distance is treated as zero: the gradient of a distance is undefined at its
// minimum, and the agent has nothing left to do.
constexpr double kZeroDistance = 1e-12;

// A moving average over about kApproachCycles samples, the first sample taken as it is.
double averaged(double average, double sample, bool first) { return first ? sample : average + (sample - average) / kApproachCycles; }

// The approach speed's moving average (SharedState), before the shared state takes this cycle's
// target and distance; on a first cycle the memory starts afresh.
void track_approach(const Vec3& target, double target_distance, double period, AgentData& agents) {
  SharedState& s = agents.shared;
  if (!agents.shared_before) {
    s.approach_speed = std::numeric_limits<double>::infinity();
    s.approach_samples = 0;
    s.balance_zone = 1;
    s.hand_speed_average = 0;
    s.hand_speed_samples = 0;
    s.carriers_reach = false;
    return;
  }
  if (target != s.target) return;  // a waypoint passed: its distance says nothing of progress
  ++s.approach_samples;
  const double speed = (s.target_distance - target_distance) / period;
  s.approach_speed = averaged(s.approach_speed, speed, std::isinf(s.approach_speed));
}

// The hand speed's moving average (SharedState), from this cycle's measured velocity.
void track_hand_speed(AgentData& agents) {
  SharedState& s = agents.shared;
  if (!s.hand_velocity_known) return;
  s.hand_speed_average = averaged(s.hand_speed_average, s.hand_velocity.norm(), s.hand_speed_samples == 0);
  ++s.hand_speed_samples;
}

// Body b on its own, in the world frame: its mass, its mass times its COM, and the hand point
// (world) if the hand is on it.
Subtree own_body(const BodyMass& body, const Frame& world_from_body, bool has_hand, const Vec3& hand) {
  return {has_hand, has_hand ? hand : Vec3::Zero(), body.mass, body.mass * world_from_body.act(body.com)};
}

// Eq. 3 on the subtree's first mass moment, about `axis` through the joint at `origin` (world).
Vec3 moment_derivative_about(bool revolute, const Vec3& axis, const Vec3& origin, const Subtree& sub) {
  return revolute ? Vec3(axis.cross(sub.first_moment - sub.mass * origin)) : Vec3(sub.mass * axis);
}

}  // namespace

void Subtree::add(const Subtree& child) {
  if (child.has_hand) {
    has_hand = true;
    hand = child.hand;
  }
  mass += child.mass;
  first_moment += child.first_moment;
}

AgentData make_agent_data(const Model& model) {
  const int n = model.size();
  AgentData a;
  a.subtree.resize(n);
  a.hand_derivative.assign(n, Vec3::Zero());
  a.moment_derivatives.assign(n, Vec3::Zero());
  a.grad_target = Eigen::VectorXd::Zero(n);
  a.grad_com = Eigen::VectorXd::Zero(n);
  a.step = Eigen::VectorXd::Zero(n);
  a.step_low = Eigen::VectorXd::Zero(n);
  a.step_high = Eigen::VectorXd::Zero(n);
  a.step_scale = Eigen::VectorXd::Ones(n);
  a.last_asked_step = Eigen::VectorXd::Zero(n);
  a.heading = Eigen::VectorXd::Zero(n);
  a.turn_asked = Eigen::VectorXd::Zero(n);
  a.turn_cycles = Eigen::VectorXi::Zero(n);
  return a;
}

void backward_sweep(const Model& model, const Data& data, const BodyPoint& hand, AgentData& agents) {
  const int n = model.size();
  const Vec3 hand_point = world_point(model, data, hand);
  // The arrays are read through locals: Eigen's vector stores may alias anything, and every one
  // would otherwise reload every container's data pointer and size.
  const BodyMass* const bodies = model.bodies.data();
  const JointModel* const joints = model.joints.data();
  const Frame* const frames = data.world_from_body.data();
  Subtree* const subtrees = agents.subtree.data();
  for (int i = 0; i < n; ++i) subtrees[i] = own_body(bodies[i], frames[i], hand.body == i, hand_point);
  agents.root = own_body(model.root_body, model.world_from_root, hand.body < 0, hand_point);
  // Children come after their parent, so walking backwards hands every message over complete.
  for (int i = n - 1; i >= 0; --i) {
    const int parent = joints[i].parent;
    (parent >= 0 ? subtrees[parent] : agents.root).add(subtrees[i]);
  }
}

void share(const SupportPolygon& support, const Vec3& target, double period, AgentData& agents) {
  SharedState& s = agents.shared;
  const Subtree& all = agents.root;
  const Vec3& hand = all.hand;
  const double target_distance = (hand - target).norm();
  s.hand_velocity_known = agents.shared_before;
  s.hand_velocity = s.hand_velocity_known ? Vec3((hand - s.hand) / period) : Vec3::Zero();
  track_approach(target, target_distance, period, agents);
  track_hand_speed(agents);
  agents.shared_before = true;
  s.target = target;
  s.hand = hand;
  s.total_mass = all.mass;
  s.com = all.first_moment / all.mass;
  s.target_distance = target_distance;
  s.balance = !support.empty();
  if (!s.balance) return;
  s.support_centre = support.centre;
  s.com_distance = (s.com.head<2>() - support.centre).norm();
  s.support = support_geometry(support, s.com.head<2>());
}

void retarget(const Model& model, const Data& data, const Vec3& target, AgentData& agents) {
  agents.shared.target = target;
  agents.shared.target_distance = (agents.shared.hand - target).norm();
  agent_gradients(model, data, agents);
}

void agent_gradients(const Model& model, const Data& data, AgentData& agents) {
  const SharedState& s = agents.shared;
  // Eq. 2 divides by the distance; every agent divides by the same shared value, so once here.
  const Vec3 toward_target = s.target_distance > kZeroDistance ? Vec3((s.hand - s.target) / s.target_distance) : Vec3::Zero();
  const Vec2 toward_centre = s.balance && s.com_distance > kZeroDistance
                                 ? Vec2((s.com.head<2>() - s.support_centre) / (s.com_distance * s.total_mass))
                                 : Vec2::Zero();
  // Through locals, as in backward_sweep.
  const int n = model.size();
  const JointModel* const joints = model.joints.data();
  const Subtree* const subtrees = agents.subtree.data();
  const Frame* const frames = data.world_from_body.data();
  Vec3* const hand_derivatives = agents.hand_derivative.data();
  Vec3* const moment_derivatives = agents.moment_derivatives.data();
  double* const grad_target = agents.grad_target.data();
  double* const grad_com = agents.grad_com.data();
  for (int i = 0; i < n; ++i) {
    const JointModel& joint = joints[i];
    const Subtree& sub = subtrees[i];
    const Frame& frame = frames[i];
    // Eq. 3: only i-1T_i depends on q_i. Turning about the world axis w through the joint moves a
    // point p of the subtree by w x (p - joint) per radian; sliding along it, by w.
    const Vec3 axis = world_axis(joint, frame.rotation);
    const bool revolute = joint.type == JointType::revolute;
    const Vec3 d_hand = !sub.has_hand ? Vec3::Zero() : revolute ? Vec3(axis.cross(sub.hand - frame.translation)) : axis;
    const Vec3 d_moment = moment_derivative_about(revolute, axis, frame.translation, sub);
    hand_derivatives[i] = d_hand;
    moment_derivatives[i] = d_moment;
    grad_target[i] = toward_target.dot(d_hand);
    grad_com[i] = toward_centre.dot(d_moment.head<2>());
  }
}

Vec3 moment_derivative(const Model& model, const Data& data, const AgentData& agents, int i) {
  const JointModel& joint = model.joints[i];
  const Frame& frame = data.world_from_body[i];
  return moment_derivative_about(joint.type == JointType::revolute, world_axis(joint, frame.rotation), frame.translation,
                                 agents.subtree[i]);
}

void agents_sense(const Model& model, const Data& data, const BodyPoint& hand,
                  const SupportPolygon& support, const Vec3& target, double period, AgentData& agents) {
  backward_sweep(model, data, hand, agents);
  share(support, target, period, agents);
  agent_gradients(model, data, agents);
}

double target_distance(const Model& model, const Data& data, const BodyPoint& hand, const Vec3& target) {
  return (world_point(model, data, hand) - target).norm();
}

double com_distance(const Model& model, const Data& data, const SupportPolygon& support) {
  return (center_of_mass(model, data).head<2>() - support.centre).norm();
}

}  // namespace jointly
