#include <jointly/core/controller.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jointly {

Gains uniform_gains(const Model& model, double alpha_target, double alpha_com) {
  return {Eigen::VectorXd::Constant(model.size(), alpha_target),
          Eigen::VectorXd::Constant(model.size(), alpha_com)};
}

Controller make_controller(const Model& model, BodyPoint hand, SupportPolygon support,
                           std::vector<HoldModel> holds, Gains gains, double period) {
  const auto n = static_cast<Eigen::Index>(model.size());
  if (gains.alpha_target.size() != n || gains.alpha_com.size() != n)
    throw std::invalid_argument("gains do not match the model's joints");
  return {hand, std::move(support), make_holds(model, std::move(holds)), std::move(gains),
          std::vector<char>(model.size(), 0), period};
}

CycleState make_cycle_state(const Model& model, const Eigen::VectorXd& q) {
  CycleState s{make_data(model), make_agent_data(model), make_holds_data(model), make_speed_data(model)};
  set_configuration(model, s.kinematics, q);
  forward_kinematics(model, s.kinematics);
  return s;
}

void sense(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  agents_sense(model, state.kinematics, controller.hand, controller.support, target, controller.period, state.agents);
  measure_holds(model, state.kinematics, controller.holds, state.holds);
}

namespace {

// Eq. 4 for one agent, within its speed and position limits.
double agent_step(const JointModel& joint, double q, double gamma, double alpha_target, double alpha_com,
                  double grad_target, double grad_com, double period) {
  const double wanted = -gamma * alpha_target * grad_target - (1 - gamma) * alpha_com * grad_com;
  const double reach = joint.max_speed * period;
  return std::clamp(q + std::clamp(wanted, -reach, reach), joint.lower, joint.upper) - q;
}

// The target's share of the step. Eq. 4's gamma = D1 / (D1 + D2) gives the COM objective half
// the step already where the COM is as far from the edge as from the centre, and its pull to the
// centre balances the target's pull short of targets that need the COM forward (the low ones).
// Here the COM objective only takes over once the COM is nearer the edge than the centre:
// min(1, D1 / D2), still 0 on the edge and outside, and above gamma everywhere inside.
double target_share(const SupportGeometry& g) {
  if (g.edge_distance <= 0) return 0.0;
  return g.edge_distance >= g.centre_distance ? 1.0 : g.edge_distance / g.centre_distance;
}

// How many times larger agent i's step dq, now taken (q is where it ended), could have been
// within the joint's speed and position limits, and 1 if a held leg's veto cut it from `asked`:
// then a larger coefficient would not move the joint further.
double step_headroom(const JointModel& joint, double q, double dq, double asked, double period) {
  constexpr double kRoundOff = 1e-9;
  const double size = std::abs(dq);
  if (size < std::abs(asked) * (1 - kRoundOff)) return 1;
  if (size == 0) return std::numeric_limits<double>::infinity();
  const double to_limit = dq > 0 ? joint.upper - (q - dq) : (q - dq) - joint.lower;
  return std::min(joint.max_speed * period, to_limit) / size;
}

// Each agent's part of the hand's motion in the step just taken: dP/dq_i (sensed before the step)
// times its own step, and how much further its step could have gone.
void record_contributions(const Model& model, const Controller& controller, CycleState& state) {
  SpeedData& speed = state.speed;
  const AgentData& a = state.agents;
  for (int i = 0; i < model.size(); ++i) {
    speed.contribution[i] = a.hand_derivative[i] * a.step[i];
    speed.headroom[i] = step_headroom(model.joints[i], state.kinematics.q[i], a.step[i], speed.asked[i], controller.period);
  }
}

}  // namespace

void adapt_speed(const Controller& controller, CycleState& state) {
  SpeedData& speed = state.speed;
  const Vec3& velocity = state.agents.shared.hand_velocity;
  if (!speed.active || !state.agents.shared.hand_velocity_known) {
    speed.saturated = false;  // nothing measured yet: the first cycle keeps K_s = 1
    return;
  }
  const SpeedSignal signal = speed_signal(velocity, speed.desired, controller.period);
  speed.saturated = speed_out_of_reach(speed, signal);
  if (speed.mode == SpeedProfile::Mode::central) {
    speed.gain.setConstant(central_speed_gain(speed.gain[0], signal, hand_can_speed_up(speed, signal)));
    return;
  }
  for (Eigen::Index i = 0; i < speed.gain.size(); ++i)
    speed.gain[i] = agent_speed_gain(speed.gain[i], speed.contribution[i], speed.limited(i), signal);
}

void step(const Model& model, const Controller& controller, CycleState& state) {
  AgentData& a = state.agents;
  const double gamma = a.shared.balance ? target_share(a.shared.support) : 1.0;
  const Eigen::VectorXd& speed_gain = state.speed.gain;
  for (int i = 0; i < model.size(); ++i) {
    const bool free = !controller.locked[i] && !controller.holds.held[i];
    // K_s,i multiplies alpha_i (section 5.3), hence the whole of eq. 4, before the limits.
    a.step[i] = free ? agent_step(model.joints[i], state.kinematics.q[i], gamma,
                                  speed_gain[i] * controller.gains.alpha_target[i],
                                  speed_gain[i] * controller.gains.alpha_com[i], a.grad_target[i], a.grad_com[i],
                                  controller.period)
                     : 0.0;
  }
  if (state.speed.active) state.speed.asked = a.step;
  step_holding_feet(model, controller.holds, controller.locked, controller.period, state.kinematics, state.holds, a.step);
  if (state.speed.active) record_contributions(model, controller, state);
}

void control_cycle(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  sense(model, controller, target, state);
  step(model, controller, state);
}

}  // namespace jointly
