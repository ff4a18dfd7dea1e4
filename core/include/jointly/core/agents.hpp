// The joint agents (paper, section 3) and the messages they exchange.
//
// One agent per actuated joint. In a cycle:
//  1. forward sweep, root to leaves: agent i is handed 0T_{i-1} (its parent body's world frame),
//     computes its own transform from its own q_i, and hands 0T_i to its children;
//  2. backward sweep, leaves to root: agent i hands its parent what lies beyond it, in the world
//     frame every agent is handed: the hand point (if the hand is in its subtree), and the mass
//     and first mass moment of its subtree. This is the paper's iT_n, plus what the COM objective
//     needs; kept in world coordinates rather than the parent's frame, nothing has to be turned
//     on its way up;
//  3. the root turns the totals into the shared values (hand and COM positions, gamma, and the
//     hand's velocity from one cycle to the next), which are propagated to every agent like the
//     target itself (section 3.1);
//  4. each agent computes dP/dq_i by eq. 3 from its own frame and its subtree only (its axis in the
//     world, crossed with the subtree's point less its joint's position), and its step
//     by eq. 1, 2 and 4. No agent reads another agent's q or a Jacobian.
#pragma once

#include <jointly/core/model.hpp>
#include <jointly/core/support.hpp>

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace jointly {

// What an agent's subtree amounts to, in the world frame; it is also the agent's message to its
// parent.
struct Subtree {
  bool has_hand = false;
  Vec3 hand = Vec3::Zero();          // world
  double mass = 0;
  Vec3 first_moment = Vec3::Zero();  // sum of m_k c_k, c_k in the world frame

  void add(const Subtree& child);
};

// Propagated to every agent once the backward sweep has reached the root.
struct SharedState {
  Vec3 target = Vec3::Zero();
  Vec3 hand = Vec3::Zero();   // world
  Vec3 com = Vec3::Zero();    // world
  double total_mass = 0;
  double target_distance = 0;  // eps_target
  double com_distance = 0;     // eps_COM, from the floor projection of the COM to the support centre
  Vec2 support_centre = Vec2::Zero();
  SupportGeometry support;     // D1, D2 and gamma
  bool balance = false;        // whether there is a support polygon to stay in
  Vec3 hand_velocity = Vec3::Zero();  // m/s, the hand's motion over the last step
  bool hand_velocity_known = false;   // false on the first cycle: no step measured yet
  // m/s: how fast the hand has lately been closing on the target, a moving average over about
  // kApproachCycles cycles of the target distance's decrease (a new target does not count);
  // infinite until a second cycle measures it.
  double approach_speed = std::numeric_limits<double>::infinity();
  // How many cycles' speeds that average holds. A hand that starts from rest, its joints held to
  // their acceleration limits, is slow at first: the zone waits for a full window (controller.hpp).
  int approach_samples = 0;
  // The balance zone's width as a share of D2, in (0, 1]: the COM objective acts where
  // D1 < balance_zone D2 (controller.hpp). Starts at 1 and narrows while the hand stalls; a first
  // cycle (shared_before false) puts it back.
  double balance_zone = 1;
  // m/s: the hand's speed, a moving average over about kApproachCycles cycles (whatever its
  // target), and how many cycles it holds; a first cycle starts it afresh.
  double hand_speed_average = 0;
  int hand_speed_samples = 0;
  // Whether the hip carriers (the joints between the root and a held leg: the support leg) pull on
  // the target too, or only keep the balance (controller.hpp). A first cycle puts it back.
  bool carriers_reach = false;
  // Whether the hand is to stop at the target (the last waypoint), not pass through it on its way
  // (an earlier waypoint, a path's attractor, a detour). Set by whoever hands out the target.
  bool stops_at_target = true;
};

// The approach speed's averaging window, in cycles.
inline constexpr double kApproachCycles = 40;

struct AgentData {
  std::vector<Subtree> subtree;  // subtree[i]: what agent i knows of the bodies beyond its joint
  Subtree root;
  SharedState shared;
  bool shared_before = false;    // `shared` holds a previous cycle's values (the root's memory)
  std::vector<Vec3> hand_derivative;  // dP_hand / dq_i (eq. 3, world frame), 0 off the hand's path
  std::vector<Vec3> moment_derivatives;  // moment_derivative(i) of every agent, kept for the gravity torques
  Eigen::VectorXd grad_target;   // d eps_target / d q_i
  Eigen::VectorXd grad_com;      // d eps_COM / d q_i
  Eigen::VectorXd step;          // Delta q_i of this cycle (of the last one, until step() takes the next)
  // The steps each agent may take in this cycle, step_low <= dq_i <= step_high: its speed and
  // acceleration limits (controller.hpp); the held legs' veto keeps the hip carriers within them.
  Eigen::VectorXd step_low, step_high;
  double speed_share = 1;        // the share of its speed limit every agent could use in it (controller.hpp)
  Eigen::VectorXd step_scale;       // each agent's own damping of its step, in (0, 1]
  Eigen::VectorXd last_asked_step;  // and the step eq. 4 asked of it last cycle, undamped (controller.hpp)
  // Each agent's turning back (controller.hpp, Controller::turn_demand): the sign of the last
  // step it took that was not 0 (0 before its first), and the sum of |step| asked of it against
  // that direction and the cycles it was asked so, since it was last asked its way.
  Eigen::VectorXd heading;
  Eigen::VectorXd turn_asked;
  Eigen::VectorXi turn_cycles;
};

AgentData make_agent_data(const Model& model);

// Step 2: leaves to root. Needs the frames of a forward sweep (forward_kinematics).
void backward_sweep(const Model& model, const Data& data, const BodyPoint& hand, AgentData& agents);

// Step 3: the root's totals become the shared state; the hand's velocity is its displacement
// since the last share() over `period` (sharing once per cycle).
void share(const SupportPolygon& support, const Vec3& target, double period, AgentData& agents);

// A new target for the agents within a cycle (a waypoint just passed): the shared target and its
// distance, then the gradients; what was sensed of the body (hand velocity included) is kept.
void retarget(const Model& model, const Data& data, const Vec3& target, AgentData& agents);

// Step 4, gradient part: eq. 2 and 3 for both objectives, each agent on its own.
// Keeps each agent's moment_derivative() in agents.moment_derivatives.
void agent_gradients(const Model& model, const Data& data, AgentData& agents);

// The three steps above, on frames that are current: gradients of both objectives for every agent.
void agents_sense(const Model& model, const Data& data, const BodyPoint& hand,
                  const SupportPolygon& support, const Vec3& target, double period, AgentData& agents);

// Eq. 3 applied to agent i's subtree: the derivative, with respect to q_i, of the first mass
// moment (sum m_k c_k) of the bodies beyond joint i, in the world frame. From agent i's own frame
// and subtree message only; backward_sweep() must have run.
Vec3 moment_derivative(const Model& model, const Data& data, const AgentData& agents, int i);

// The true objectives from a forward-kinematics state (the oracles the agents' gradients are
// checked against).
double target_distance(const Model& model, const Data& data, const BodyPoint& hand, const Vec3& target);
double com_distance(const Model& model, const Data& data, const SupportPolygon& support);

}  // namespace jointly
