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
          std::vector<char>(model.size(), 0), period, CollisionModel{}, ClearanceOptions{}, {}};
}

CycleState make_cycle_state(const Model& model, const Eigen::VectorXd& q) {
  CycleState s{make_data(model), make_agent_data(model), make_holds_data(model), make_speed_data(model),
               make_clearance_data(model)};
  set_configuration(model, s.kinematics, q);
  forward_kinematics(model, s.kinematics);
  return s;
}

void sense(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  agents_sense(model, state.kinematics, controller.hand, controller.support, target, controller.period, state.agents);
  sense_clearance(model, controller.collision, controller.clearance, state.kinematics, state.clearance);
  measure_holds(model, state.kinematics, controller.holds, state.holds);
  ask_carriers(model, state.kinematics, controller.holds, controller.locked, state.holds);
}

namespace {

// Eq. 4 for one agent, within its position limits and [low, high] (its speed and acceleration
// limits this cycle).
double agent_step(const JointModel& joint, double q, double asked, double low, double high) {
  return std::clamp(q + std::clamp(asked, low, high), joint.lower, joint.upper) - q;
}

// The target's share of the step. Eq. 4's gamma = D1 / (D1 + D2) gives the COM objective half
// the step already where the COM is as far from the edge as from the centre, and its pull to the
// centre balances the target's pull short of targets that need the COM forward (the low ones).
// Here the COM objective only takes over once the COM is nearer the edge than `zone` times the
// centre: min(1, D1 / (zone D2)), still 0 on the edge and outside, and above gamma everywhere
// inside for zone <= 1.
double target_share(const SupportGeometry& g, double zone) {
  if (g.edge_distance <= 0) return 0.0;
  const double width = zone * g.centre_distance;
  return g.edge_distance >= width ? 1.0 : g.edge_distance / width;
}

// Whether the hand closes on its target too slowly: its approach speed, averaged over a full
// window (a hand starting from rest is no crawl), below kStallSpeed or its distance over
// kArrivalHorizon.
bool hand_crawls(const SharedState& shared) {
  const double slow = std::max(kStallSpeed, shared.target_distance / kArrivalHorizon);
  return shared.approach_speed < slow && shared.approach_samples >= kApproachCycles;
}

// The balance zone's narrowing (controller.hpp). Where the hand stalls with the COM still well
// inside (the target's and the COM objective's pulls in balance, or a joint that could help held on
// its limit by the COM's pull), the target takes a larger share of the COM's room, but only then: a
// zone narrowed from the start reached more under failures (jointly tolerance, k = 8: 93.3 ->
// 95.3 % with 0.35) and made the agents chatter 33 % more round obstacles. Where the hand is paced (by
// the speed law, or slowed by the clearance objective) a slow hand is no stall, and narrowing there
// only added chatter (the obstacle training scenario's mean 1.43 -> 1.61) and energy (speed
// training 197 -> 237 J). The zone never widens back within an episode, so that it cannot cycle
// with the stall it answers. A hand that crawls (it would need more than kArrivalHorizon at its
// approach speed) is stalled too: such hands ran to the cycle limit 1.5-2 cm short, with the COM
// still centimetres inside the edge. The average is judged once it holds a full window: a hand
// starting from rest is no crawl.
void narrow_balance_zone(const CycleState& state, bool crawls, SharedState& shared) {
  const bool paced = state.speed.active || state.clearance.priority > 0;
  if (crawls && !paced)
    shared.balance_zone = std::max(kNarrowestBalanceZone, shared.balance_zone * kZoneNarrowing);
}

// Whether the hip carriers pull on the target yet (controller.hpp): from the start unless they
// wait for a stall, or where the hand is paced by its speed law; else
// once the hand's speed has averaged below kCarrierStallSpeed over a full window, or it crawls as
// the balance zone judges it (without it the floor target's hand crawled into a stall detour
// before the leg joined: 1386 cycles, against 446). The flag never drops within an episode, so
// that the carriers cannot cycle with the stall they answer.
void let_carriers_reach(const Controller& controller, const CycleState& state, bool crawls, SharedState& shared) {
  const bool from_start = !controller.carriers_wait_for_stall || state.speed.active;
  const bool stalled = shared.hand_speed_samples >= kApproachCycles && shared.hand_speed_average < kCarrierStallSpeed;
  if (from_start || stalled || crawls) shared.carriers_reach = true;
}

// Whether agent i follows the objectives: neither locked nor in a held leg.
bool agent_is_free(const Controller& controller, int i) { return !controller.locked[i] && !controller.holds.held[i]; }

// The share of its speed limit every agent may use in this cycle's step (controller.hpp): D1 over
// how far all the free agents at their speed limits together could carry the COM's floor
// projection in one cycle, at most 1. Agent i's part of that reach is its own
// |dc/dq_i| qdot_max,i T (|x| + |y|, no smaller than the length: a safe bound without a root);
// the sum over the agents is gathered as the subtree masses are, one number for all.
double com_speed_share(const Model& model, const Controller& controller, const AgentData& a) {
  if (!a.shared.balance) return 1.0;
  double reach = 0;
  for (int i = 0; i < model.size(); ++i) {
    if (!agent_is_free(controller, i)) continue;
    const Vec3& d = a.moment_derivatives[i];
    reach += (std::abs(d.x()) + std::abs(d.y())) * model.joints[i].max_speed;
  }
  reach *= controller.period / a.shared.total_mass;
  const double room = std::max(0.0, a.shared.support.edge_distance);
  return reach > room ? room / reach : 1.0;
}

// How far agent i may move in one cycle: its speed limit's share over one period.
double speed_reach(const JointModel& joint, const AgentData& a, double period) {
  return a.speed_share * joint.max_speed * period;
}

// The steps agent i may take in this cycle: within its speed reach and, unless the hand's speed law
// paces it, no faster than its acceleration limit lets it speed up from its own last step `last`
// (a step against the last one starts from rest). Slowing down, and stopping, are never limited:
// the speed share and the veto must be able to hold a joint at once. Under the speed law the
// limit fought the law's own loop: K_s grew while the joints caught up, then overshot (the hand's
// speed left the 10 % band for a tenth of a second).
void step_interval(const JointModel& joint, double reach, double period, bool paced, double last, double& low, double& high) {
  if (paced) {
    low = -reach;
    high = reach;
    return;
  }
  const double speed_up = joint.max_acceleration * period * period;
  const double onwards = std::min(reach, std::abs(last) + speed_up), back = std::min(reach, speed_up);
  low = last < 0 ? -onwards : -back;
  high = last > 0 ? onwards : back;
}

// Agent i's step, if it goes the way the target pulls, no larger than the agent could still stop
// within at its acceleration limit before its own closest approach: the point where the hand,
// moved along dP/dq_i alone, comes nearest the target, |g_i| eps / |dP/dq_i|^2 rad away (g_i the
// target gradient of eq. 2, eps the shared target distance). Without it a fast agent sped up at
// its acceleration limit, asking ever more, until its gradient turned; it stopped at once, and
// turned back for what it had overshot (docs/controller.md, "Smooth motion"). Only on the way to where the
// hand stops (SharedState::stops_at_target), and `skip` where braking is off or a speed law or the
// clearance objective paces the hand; a joint without an acceleration limit can stop at once.
// Slowing down stays free, so the cap holds at once.
double braked(double asked, double target_part, const JointModel& joint, const AgentData& a, int i, double period,
              bool skip) {
  if (skip || !a.shared.stops_at_target || asked * target_part <= 0 || !std::isfinite(joint.max_acceleration))
    return asked;
  const double lever = a.hand_derivative[i].squaredNorm();
  if (lever <= 0) return asked;
  const double to_closest = std::abs(a.grad_target[i]) * a.shared.target_distance / lever;
  const double cap = std::sqrt(2 * joint.max_acceleration * period * period * to_closest);
  return std::clamp(asked, -cap, cap);
}

// Below this target share (the COM within a fifth of its distance to the centre from the edge)
// the balance part of a step is never damped: there it must answer at once.
constexpr double kBalanceFirstShare = 0.2;

// Each agent damps its own step when it turns back (Rprop's rule, on the agent's own history
// only): a step asked against the one asked last cycle shrinks the scale by kTurnDamping, every
// other cycle lets it grow back by kRegrowth up to 1 (if `may_regrow`). The paper's fixed gains
// are kept wherever the agent goes one way. Where a gain is too large for the curvature it meets
// (a locked shoulder leaves the hand to the legs and the chest, whose long levers move it by
// centimetres per cycle) eq. 4 overshoots every cycle and the joints reverse at their speed limit;
// and near a body the target, clearance and balance parts of a knee's or an ankle's step are each
// 2-5 mrad and cancel to a few tenths of a mrad whose sign flips every cycle (the three objectives'
// balance point oscillates). The turn is judged on the whole step, the balance part included, since
// it is the sum that flips while the target and clearance parts alone keep their sign; and the
// whole step is scaled, so that damping moves no balance point: scaling the target's part alone
// would let the balance part win, then lose as the scale grows back, a slower oscillation of its
// own. Only near the support edge (target share below kBalanceFirstShare) is the balance part left
// whole.
double damped_step(double pull, double balance, bool balance_first, bool may_regrow, double& last_asked, double& scale) {
  constexpr double kTurnDamping = 0.5, kRegrowth = 1.2;
  const double asked = pull + balance;
  scale = asked * last_asked < 0 ? scale * kTurnDamping : may_regrow ? std::min(1.0, scale * kRegrowth) : scale;
  last_asked = asked;
  return scale * pull + (balance_first ? balance : scale * balance);
}

// Whether agent i holds still instead of turning back (controller.hpp): asked `asked`, `against`
// its last motion (a.heading[i]) or not.
bool holds_its_turn(const Controller& controller, bool against, double asked, int i, AgentData& a) {
  if (!against) {
    a.turn_asked[i] = 0;
    a.turn_cycles[i] = 0;
    return false;
  }
  a.turn_asked[i] += std::abs(asked);
  ++a.turn_cycles[i];
  return a.turn_asked[i] < controller.turn_demand && a.turn_cycles[i] * controller.period <= controller.longest_turn_hold;
}

// How many times larger agent i's step dq, now taken (q is where it ended), could have been
// within the joint's speed and position limits, and 1 if a held leg's veto cut it from `asked`:
// then a larger coefficient would not move the joint further.
double step_headroom(const JointModel& joint, double q, double dq, double asked, double reach) {
  constexpr double kRoundOff = 1e-9;
  const double size = std::abs(dq);
  if (size < std::abs(asked) * (1 - kRoundOff)) return 1;
  if (size == 0) return std::numeric_limits<double>::infinity();
  const double to_limit = dq > 0 ? joint.upper - (q - dq) : (q - dq) - joint.lower;
  return std::min(reach, to_limit) / size;
}

// Each agent's part of the hand's motion in the step just taken: dP/dq_i (sensed before the step)
// times its own step, and how much further its step could have gone.
void record_contributions(const Model& model, CycleState& state) {
  SpeedData& speed = state.speed;
  const AgentData& a = state.agents;
  for (int i = 0; i < model.size(); ++i) {
    speed.contribution[i] = a.hand_derivative[i] * a.step[i];
    // An agent damping its own turn (step_scale < 1) counts as limited too: raising its K_s,i
    // would only undo the damping.
    const double reach = a.step[i] > 0 ? a.step_high[i] : -a.step_low[i];
    speed.headroom[i] = a.step_scale[i] < 1 ? 1.0
                        : step_headroom(model.joints[i], state.kinematics.q[i], a.step[i], speed.asked[i], reach);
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
  const SpeedSignal signal = speed_signal(velocity, speed.desired, speed.previous_desired, controller.period);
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
  const bool crawls = hand_crawls(a.shared);  // both read it; the zone's narrowing leaves it as it is
  narrow_balance_zone(state, crawls, a.shared);
  let_carriers_reach(controller, state, crawls, a.shared);
  const double gamma = a.shared.balance ? target_share(a.shared.support, a.shared.balance_zone) : 1.0;
  const Eigen::VectorXd& speed_gain = state.speed.gain;
  const double clear = state.clearance.priority;
  const double clearance_weight = std::max(gamma, clear) * clear * controller.clearance.gain;
  const bool balance_first = gamma < kBalanceFirstShare;
  a.speed_share = com_speed_share(model, controller, a);
  for (int i = 0; i < model.size(); ++i) {
    const JointModel& joint = model.joints[i];
    const double reach = speed_reach(joint, a, controller.period);
    if (!agent_is_free(controller, i)) {
      a.step_low[i] = -reach;
      a.step_high[i] = reach;
      a.step[i] = 0;
      continue;
    }
    // K_s,i multiplies alpha_i (section 5.3), hence the whole of eq. 4, before the limits.
    // A hip carrier waiting for a stall keeps only the balance (let_carriers_reach): neither the
    // target nor the clearance objective moves it yet. Where the hand starts inside an obstacle's
    // zone (a bar beside it) the waiting right knee and ankle took the clearance step alone, the
    // whole body swung away; once they joined, their target, clearance and balance parts
    // cancelled to a tenth of each, and the held left leg followed their changing sum: 19 of the
    // 34 joint turns of that 1.6 s episode, and the default gains' one episode beyond the bounds.
    const bool waits = controller.holds.carries_hips[i] && !a.shared.carriers_reach;
    const double target_weight = waits ? 0.0 : gamma * (1 - clear);
    const double target_part = -target_weight * speed_gain[i] * controller.gains.alpha_target[i] * a.grad_target[i];
    const double com_part = -(1 - gamma) * speed_gain[i] * controller.gains.alpha_com[i] * a.grad_com[i];
    const double clearance_part = waits ? 0.0 : -clearance_weight * state.clearance.gradient[i];
    // The held legs' request to keep off their limits (hold.hpp, ask_carriers), for hip carriers,
    // paced by K_s,i as the objectives are: under speed control every motion is the speed law's to
    // scale. Left out under speed control before the distributed law scaled the hand's motion as
    // a whole, it left the held hip yaw on its limit and the closure vetoing in 536 of 905 cycles
    // (a held-out low target with the chest failed), and central mode missed the chatter bounds on
    // all 60 low targets at 0.2 m/s. Taken unscaled, it carried the hand at up to 0.56 m/s (0.15
    // asked) while the held hip yaw ran onto its limit; taken at min(1, K_s,i), as unscaled, it
    // left a held-out speed episode beyond the chatter bounds.
    const double legs_request = speed_gain[i] * state.holds.carrier_request[i];
    // An agent asked against its last motion (it may hold its turn, below) keeps its damping as it
    // is: regrown while held, it turned back undamped (a hinge whose gain overshoots turned 41
    // times in 200 cycles, against at most 13 with the damping alone).
    const double pull = target_part + clearance_part + legs_request;
    const bool may_hold = !balance_first && !state.speed.active;
    const bool against = may_hold && (pull + com_part) * a.heading[i] < 0;
    const double asked = braked(damped_step(pull, com_part, balance_first, !against, a.last_asked_step[i], a.step_scale[i]),
                                target_part, joint, a, i, controller.period,
                                !controller.brakes_for_target || state.speed.active || clear > 0);
    step_interval(joint, reach, controller.period, state.speed.active, a.step[i], a.step_low[i], a.step_high[i]);
    a.step[i] = holds_its_turn(controller, against, asked, i, a)
                    ? 0.0
                    : agent_step(joint, state.kinematics.q[i], asked, a.step_low[i], a.step_high[i]);
  }
  if (state.speed.active) state.speed.asked = a.step;
  step_holding_feet(model, controller.holds, controller.locked, controller.period, {a.step_low, a.step_high},
                    state.kinematics, state.holds, a.step);
  for (int i = 0; i < model.size(); ++i)
    if (a.step[i] != 0) a.heading[i] = a.step[i] > 0 ? 1.0 : -1.0;
  if (state.speed.active) record_contributions(model, state);
}

void control_cycle(const Model& model, const Controller& controller, const Vec3& target, CycleState& state) {
  sense(model, controller, target, state);
  step(model, controller, state);
}

}  // namespace jointly
