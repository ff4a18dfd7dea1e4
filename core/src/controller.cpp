#include <jointly/core/controller.hpp>
#include <jointly/core/hold.hpp>

#include <algorithm>
#include <stdexcept>

namespace jointly {

Gains uniform_gains(const Model& model, double alpha_target, double alpha_com) {
  return {Eigen::VectorXd::Constant(model.size(), alpha_target),
          Eigen::VectorXd::Constant(model.size(), alpha_com)};
}

Controller make_controller(const Model& model, BodyPoint hand, SupportPolygon support,
                           std::vector<FootHold> holds, Gains gains, double period) {
  const auto n = static_cast<Eigen::Index>(model.size());
  if (gains.alpha_target.size() != n || gains.alpha_com.size() != n)
    throw std::invalid_argument("gains do not match the model's joints");
  Controller c;
  c.hand = hand;
  c.support = std::move(support);
  c.holds = std::move(holds);
  c.gains = std::move(gains);
  c.locked.assign(model.size(), 0);
  c.held.assign(model.size(), 0);
  c.carries_hips.assign(model.size(), 0);
  for (FootHold& h : c.holds) {
    if (h.leg.empty()) throw std::invalid_argument("foot hold '" + h.link + "' has no leg to hold it");
    for (int j : h.leg) c.held[j] = 1;
    const int hip = model.joints[h.leg.front()].parent;
    h.hips = hip >= 0 ? model.path_from_root(hip) : std::vector<int>{};
    for (int j : h.hips) c.carries_hips[j] = 1;
  }
  c.period = period;
  return c;
}

CycleState make_cycle_state(const Model& model, const Eigen::VectorXd& q) {
  CycleState s{make_data(model), make_agent_data(model), q, q, q, q};
  set_configuration(model, s.kinematics, q);
  forward_kinematics(model, s.kinematics);
  return s;
}

void sense(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  agents_sense(model, state.kinematics, controller.hand, controller.support, target, state.agents);
}

namespace {

// Eq. 4 for one agent, within its speed and position limits.
double agent_step(const JointModel& joint, double q, double gamma, double alpha_target, double alpha_com,
                  double grad_target, double grad_com, double period) {
  const double wanted = -gamma * alpha_target * grad_target - (1 - gamma) * alpha_com * grad_com;
  const double reach = joint.max_speed * period;
  return std::clamp(q + std::clamp(wanted, -reach, reach), joint.lower, joint.upper) - q;
}

void save(CycleState& s) {
  s.saved_q = s.kinematics.q;
  s.saved_cos = s.kinematics.cos_q;
  s.saved_sin = s.kinematics.sin_q;
}

void restore(CycleState& s) {
  s.kinematics.q = s.saved_q;
  s.kinematics.cos_q = s.saved_cos;
  s.kinematics.sin_q = s.saved_sin;
}

// Moves every agent by its step from the saved state and lets the legs follow. On failure the
// saved state is back, and the answer says why. With no hip-carrier moving, the legs have nothing
// to follow.
HoldResult try_steps(const Model& model, const Controller& controller, CycleState& s) {
  restore(s);
  for (int i = 0; i < model.size(); ++i)
    if (s.agents.step[i] != 0) move_joint(model, s.kinematics, i, s.agents.step[i]);
  forward_kinematics(model, s.kinematics);
  HoldResult all{true, true, 0.0};
  for (const FootHold& hold : controller.holds) {
    const HoldResult r = restore_hold(model, s.kinematics, hold, s.saved_q, controller.period);
    all = {all.converged && r.converged, all.within_range && r.within_range, std::max(all.speed_ratio, r.speed_ratio)};
    if (!r.converged || !r.within_range) break;
  }
  if (all.ok()) return all;
  restore(s);
  forward_kinematics(model, s.kinematics);
  return all;
}

void stop_hip_carriers(const Controller& controller, Eigen::VectorXd& step) {
  for (Eigen::Index i = 0; i < step.size(); ++i)
    if (controller.carries_hips[i]) step[i] = 0;
}

}  // namespace

void step(const Model& model, const Controller& controller, CycleState& state) {
  AgentData& a = state.agents;
  const double gamma = a.shared.balance ? a.shared.support.gamma : 1.0;
  for (int i = 0; i < model.size(); ++i) {
    const bool free = !controller.locked[i] && !controller.held[i];
    a.step[i] = free ? agent_step(model.joints[i], state.kinematics.q[i], gamma,
                                  controller.gains.alpha_target[i], controller.gains.alpha_com[i],
                                  a.grad_target[i], a.grad_com[i], controller.period)
                     : 0.0;
  }
  save(state);
  // Each held leg vetoes what it cannot follow of the hips' step and predicts its own answer.
  state.vetoed = false;
  for (const FootHold& hold : controller.holds)
    state.vetoed = fit_hip_step(model, state.kinematics, hold, controller.period, a.step) || state.vetoed;
  HoldResult legs = try_steps(model, controller, state);
  if (!legs.ok()) {
    // The first order was not enough: the agents that carry a hip take their steps one at a time,
    // each kept only if the legs can follow it together with those kept before; the legs start
    // their closure from where they stand.
    state.vetoed = true;
    for (int i = 0; i < model.size(); ++i)
      if (controller.held[i]) a.step[i] = 0;
    Eigen::VectorXd& wanted = state.wanted_step;
    wanted = a.step;
    stop_hip_carriers(controller, a.step);
    for (int i = 0; i < model.size(); ++i) {
      if (!controller.carries_hips[i] || wanted[i] == 0) continue;
      a.step[i] = wanted[i];
      if (!try_steps(model, controller, state).ok()) a.step[i] = 0;
    }
    try_steps(model, controller, state);
  }
  // What every joint actually did this cycle, the legs' closure included.
  a.step = state.kinematics.q - state.saved_q;
}

void control_cycle(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  sense(model, controller, target, state);
  step(model, controller, state);
}

}  // namespace jointly
