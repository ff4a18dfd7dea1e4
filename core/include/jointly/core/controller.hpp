// One control cycle of the whole agent society: sense (the sweeps of agents.hpp), then step.
#pragma once

#include <jointly/core/agents.hpp>
#include <jointly/core/clearance.hpp>
#include <jointly/core/hold.hpp>
#include <jointly/core/model.hpp>
#include <jointly/core/speed.hpp>
#include <jointly/core/support.hpp>

#include <Eigen/Core>
#include <vector>

namespace jointly {

// The two gains of every agent (eq. 4), indexed like the joints.
struct Gains {
  Eigen::VectorXd alpha_target;
  Eigen::VectorXd alpha_com;
};

Gains uniform_gains(const Model& model, double alpha_target, double alpha_com);

// A joint turns back only once the steps asked of it against its last motion add up to
// kTurnDemand, or after kLongestTurnHold (Controller::turn_demand and longest_turn_hold; step()
// below). The demand is a few cycles of an arm agent's step under the default gains and hundreds
// of the tenth-of-a-milliradian steps that flip sign at a joint's turning point or where the
// objectives balance each other; the longest hold lets a crawling hand's small but steady asks
// turn a joint too (without it a crawling tolerance trial ran to the cycle limit;
// docs/controller.md, "Smooth motion").
inline constexpr double kTurnDemand = 0.05;      // rad
inline constexpr double kLongestTurnHold = 0.4;  // s

struct Controller {
  BodyPoint hand;
  SupportPolygon support;       // empty: no balance objective (a fixed-base arm)
  Holds holds;                  // the feet held by their legs besides the root foot
  Gains gains;
  std::vector<char> locked;     // failed agents: they never move, and still relay messages
  double period = 0.005;        // s
  CollisionModel collision;     // the bodies' shapes and self-collision pairs (none: no clearance objective)
  ClearanceOptions clearance;
  // m, world frame: where the episode runner sends the hand when it stalls short of its target,
  // as offsets from the target, one per stall in this order (episode.hpp). None: a stall ends the
  // episode.
  std::vector<Vec3> stall_detours;
  // Whether the hip carriers wait for a stall before they pull on the target (kCarrierStallSpeed
  // below); false: eq. 4 for every agent from the start, as in the paper.
  bool carriers_wait_for_stall = false;
  // rad: how much every agent must be asked to step against its last motion, summed over the
  // cycles since, before it turns back; until then, and for at most longest_turn_hold (s), it
  // holds still (step() below). 0: it turns at once, as in the paper.
  double turn_demand = kTurnDemand;
  double longest_turn_hold = kLongestTurnHold;
  // Whether every agent brakes for the target (step() below): on its way to where the hand stops,
  // no faster than it could stop at its acceleration limit before its own closest approach to it.
  // false: it speeds on until its gradient turns, as in the paper.
  bool brakes_for_target = false;
};

// Checks that the sizes agree with the model; no agent is locked yet.
Controller make_controller(const Model& model, BodyPoint hand, SupportPolygon support,
                           std::vector<HoldModel> holds, Gains gains, double period = 0.005);

// Everything a cycle reads and writes, allocated once.
struct CycleState {
  Data kinematics;
  AgentData agents;
  HoldsData holds;
  SpeedData speed;  // the speed coefficients K_s,i and what their laws read
  ClearanceData clearance;  // the third objective (clearance.hpp); its obstacles are the task's
};

// State at configuration q, with the frames of a forward sweep.
CycleState make_cycle_state(const Model& model, const Eigen::VectorXd& q);

// Gradients of every agent for the current frames (agents_sense with the controller's data, the
// hand's velocity since the last sense(); the clearance objective's, sense_clearance), and how far
// each held foot is from where it is held.
void sense(const Model& model, const Controller& controller, const Vec3& target, CycleState& state);

// Hand speed control (speed.hpp), between sense() and step() when state.speed.active: the
// desired speed state.speed.desired is handed to every agent, and the coefficients follow the
// measured hand velocity, by eq. 6 for all (central) or by each agent's own law (distributed).
// Also says whether the desired speed is out of reach (state.speed.saturated).
void adapt_speed(const Controller& controller, CycleState& state);

// The balance zone (SharedState::balance_zone) narrows by kZoneNarrowing a cycle, down to
// kNarrowestBalanceZone, in every cycle whose approach speed (averaged over at least
// kApproachCycles cycles) is below kStallSpeed or below the target distance over
// kArrivalHorizon, unless something slows the hand on purpose: hand speed control, or a body or
// obstacle within the clearance objective's zone (lambda > 0).
inline constexpr double kStallSpeed = 0.002;  // m/s; an episode stalls below 1 mm in 200 cycles (1 s)
inline constexpr double kArrivalHorizon = 5;  // s; a quarter of the 20 s cycle limit
inline constexpr double kZoneNarrowing = 0.95;
// At 0.1 the COM objective waits until about 1 cm from the edge. One full-speed step of every
// agent (as when a detour turns back) crossed it, and a tolerance trial fell, until the agents'
// speed limits came to shrink near the edge (step() below). At 0.05 a trial still fell.
inline constexpr double kNarrowestBalanceZone = 0.1;

// With Controller::carriers_wait_for_stall (the built-in HRP-2 profile's "support_leg":
// "on-stall"), the hip carriers (Holds::carries_hips: the support leg) follow only eq. 4's balance
// part until the hand stalls: its speed, averaged over a full window of kApproachCycles cycles,
// below kCarrierStallSpeed, or its approach as slow as narrows the balance zone. From then on
// (SharedState::carriers_reach, set for the rest of the episode) they pull on the target too.
// Under hand speed control they pull from the start. Leaning the body towards the hand, and back
// once the COM came nearer the edge than the centre, was most of what the default gains' joints
// reversed (docs/controller.md, "Smooth motion"); the arm and the chest reach most targets alone, and the
// support leg joins for the ones they cannot. Round obstacles too: on 24 sampled obstacle tasks,
// 13 are within the chatter bounds with the leg waiting, 5 with it leaning from the start; the
// one task that then stalls (its target under a table top, the hand comes down on the top) is
// taken by the retreat of run_episode (episode.hpp).
inline constexpr double kCarrierStallSpeed = 0.02;  // m/s

// Eq. 4 for every agent that is neither locked nor in a held leg, multiplied by the agent's speed
// coefficient K_s,i (1 without speed control), with the clearance objective taking the part lambda
// of the target's share, or of lambda where that is larger (clearance.hpp; not multiplied by K_s,i:
// keeping clear is not slowed down), bounded by its position limits, by its speed limit times the
// cycle's speed share (AgentData::speed_share: D1 over how far all the free agents at their speed
// limits together could carry the COM's floor projection in a cycle, at most 1) and, without hand
// speed control, by its acceleration limit: the step grows by at most max_acceleration T^2 over the
// agent's own last step in the same direction, and a step against it starts from rest; slowing down
// is free (AgentData::step_low and step_high hold the interval). So near the support edge no step
// of all the agents together can carry the COM over it, to first order; each agent reads the
// shared D1 and the shared sum of the agents' own reaches, and nothing else of the others.
// The target's share is min(1, D1 / (z D2)) instead of gamma = D1 / (D1 + D2) (from the shared D1,
// D2 and balance zone z), so that the COM objective acts only where the COM is nearer the support
// edge than z times its centre; gamma's pull to the centre stalled low targets that need the COM
// forward (tests/target_share_test.cpp), and z < 1 lets a stalled hand use more of the COM's room.
// Each agent scales its step by its own step_scale: halved whenever the step eq. 4 asks of it
// turns against the one it asked last cycle, grown back by 1.2 per cycle up to 1 otherwise (a
// gradient descent that overshoots its minimum, or three objectives that balance each other with
// a step that flips every cycle, damp themselves out, from what the agent knows of itself); the
// balance part is left whole where the target's share is below 0.2. A hip carrier adds to its
// step what the held legs ask of it to keep off their limits (ask_carriers in hold.hpp; not under
// hand speed control). With Controller::brakes_for_target, a step the target's way is no larger
// than sqrt(2 max_acceleration T^2 d_i), d_i = |g_i| eps / |dP/dq_i|^2 the agent's own distance to
// where the hand, moved by it alone, would come nearest the target: it arrives there slowing down,
// as a joint that cannot stop at once must, instead of speeding on and stopping past it. Each
// agent reads its own gradient and lever, the shared target distance and whether the hand is to
// stop there (SharedState::stops_at_target); not under hand speed control nor where the clearance
// objective acts (lambda > 0: they pace the hand). An agent asked to step against its last motion
// holds still instead, until the steps so asked since add up to Controller::turn_demand, or for
// longest_turn_hold at most; not under hand speed control (the speed law paces every step), nor
// where the target's share is below 0.2 (the balance part must answer at once). An agent's small
// steps that flip sign at its turning point, or around a balance point of the objectives, never
// add up (a step asked its own way starts the sum again), while a real turn is asked of it
// firmly. Then the legs follow (step_holding_feet in hold.hpp: a leg vetoes what it cannot
// follow). Leaves the frames current, and agents.step as what every joint did; under speed
// control every agent's contribution dP/dq_i dq_i to the hand's motion and whether a limit
// clamped its step.
void step(const Model& model, const Controller& controller, CycleState& state);

// sense() then step().
void control_cycle(const Model& model, const Controller& controller, const Vec3& target, CycleState& state);

}  // namespace jointly
