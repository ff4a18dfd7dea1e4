// Keeping a second foot on the floor: the hold's model (built once, by the robot loader) and its
// per-cycle data side by side, as Pinocchio's contact-info.hpp keeps a constraint's, and the
// algorithms of the leg that holds the foot.
//
// The foot's leg (six joints on a humanoid) does not follow the objectives: it solves its own
// small closure problem. Before the agents move it vetoes what it cannot follow of the step of the
// joints that carry its hip and predicts its answer to the rest to first order; after they moved, a
// Newton iteration on the leg's Jacobian brings the foot frame back where it stands. It uses
// nothing but the leg's joints, the frame handed down to the hip and the hips' step, so it stays
// local to the leg.
//
// A locked joint never moves, wherever it is: a locked hip carrier's step stays 0 (its column is
// out of the veto), a locked leg joint is out of the leg's Jacobian. A leg with fewer than six free
// joints cannot follow every hip motion: it lets through only the hip steps whose foot motion its
// free joints can undo (see fit_hip_step).
#pragma once

#include <jointly/core/model.hpp>

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace jointly {

// A leg whose closure has a closed form, the classic analytic inverse of a humanoid's leg (HRP-2's
// kind): six revolute joints from the hip, yaw (+z), roll (+x) and pitch (+y) about axes through
// the hip point, a knee pitch (+y), then an ankle pitch (+y) and roll (+x) about axes through the
// ankle point, no rotation in any placement, the knee's and the ankle's offsets parallel in the
// sagittal (x, z) plane (lateral offsets allowed), the foot on the last joint's body and the hip
// roll's limits inside (-pi/2, pi/2). With six free joints such a leg puts its foot back in one
// step instead of a Newton iteration; any other leg, or one with a locked joint, iterates.
struct ClosedFormLeg {
  bool applies = false;
  Vec3 knee = Vec3::Zero();   // the knee joint's placement, in the thigh's frame
  Vec3 ankle = Vec3::Zero();  // the ankle pitch joint's placement, in the shank's frame
  Frame foot_pose;            // where the foot's body is held: world_pose * sole_offset^-1
  // The knee angle at which the leg is longest (0, or pi where the two offsets point opposite
  // ways), and the side the knee bends to from there (+1 or -1: the side of the middle of its
  // range). There the leg's Jacobian loses the hip-to-ankle distance: see ask_carriers.
  double knee_stretched = 0, knee_bend = 0;
};

// A foot that stands on the floor besides the root foot, and the leg that holds it there.
struct HoldModel {
  std::string link;
  std::vector<int> leg;   // joints from the hip side to the foot
  std::vector<int> hips;  // joints from the root to the leg: they carry its hip
  int body = -1;          // the body the foot belongs to
  Frame sole_offset;      // the held frame, in that body's frame
  Frame world_pose;       // where it is held
  ClosedFormLeg closed_form;
};

// The hold of the sole `sole_offset` of `body` at `world_pose`. Its leg is the path from the root
// to the foot less the joints that also carry the hand (they belong to the reaching chain). An
// empty leg means that the foot is on the root body: it stands on its own. Whether the leg's
// closure has a closed form is checked here (closed_form_leg).
HoldModel make_hold(const Model& model, std::string link, int body, const Frame& sole_offset,
                    const Frame& world_pose, const BodyPoint& hand);

// The closed form of `leg` holding the sole `sole_offset` of `body` at `world_pose`, with
// applies = false when the leg is not of that shape.
ClosedFormLeg closed_form_leg(const Model& model, const std::vector<int>& leg, int body, const Frame& sole_offset,
                              const Frame& world_pose);

// The feet a controller holds, and what that makes of each joint.
struct Holds {
  std::vector<HoldModel> feet;
  std::vector<char> held;          // joints that belong to a leg of `feet`
  std::vector<char> carries_hips;  // joints between the root and a held leg: with `held`, all that
                                   // any leg's closure depends on
  // The same as runs [first, last) of consecutive joints, for the sweeps of step_holding_feet: the
  // hip carriers, the held legs, and all the other joints.
  std::vector<std::pair<int, int>> carrier_runs, leg_runs, other_runs;
};

// Fills `held`, `carries_hips` and the runs; every foot must have a leg.
Holds make_holds(const Model& model, std::vector<HoldModel> feet);

struct HoldError {
  double position = 0;  // m
  double rotation = 0;  // rad
};

// How far the foot of `hold` is from where it is held, for the current frames.
HoldError hold_error(const Model& model, const Data& data, const HoldModel& hold);

// A leg's first order at the cycle's configuration: the foot's motion per unit motion of its
// free leg joints and of its free hip carriers (world frame, zero columns past the free joints),
// and the leg's answer to the hips, R (see fit_hip_step). Kept for a leg and carriers of at most
// six free joints each, since ask_carriers and fit_hip_step both need it in a cycle near a leg
// limit; `current` until the configuration changes.
struct LegLinearization {
  Eigen::Matrix<double, 6, 6> leg_jacobian, hip_jacobian, response;
  bool current = false;
};

// Everything the holds write during a cycle, allocated once.
struct HoldsData {
  std::vector<HoldError> errors;  // per foot, at the last sense (before the step)
  std::vector<LegLinearization> linearizations;  // per foot, sized with `errors`
  Eigen::VectorXd q_before, cos_before, sin_before;  // where the cycle's step started
  Eigen::VectorXd wanted;  // the agents' step before a leg vetoed part of it
  bool vetoed = false;     // some leg could not follow the whole of the last step
  // What the legs ask of their hip carriers this cycle to keep off their own limits (rad, per
  // joint; 0 for every other joint): see ask_carriers.
  Eigen::VectorXd carrier_request;
};

HoldsData make_holds_data(const Model& model);

// Every foot's error for the current frames (part of sensing; `errors` and `linearizations` are
// sized on the first call, and the linearizations are due again).
void measure_holds(const Model& model, const Data& data, const Holds& holds, HoldsData& hd);

// Part of sensing: each leg with a free joint within kLegLimitBand of a limit, or a closed-form
// leg's knee within kKneeStretchBand of its stretched angle, asks its free hip carriers for the
// step that turns the hips away from what pins it, the gradient step
// -kLegLimitRequest R^T dphi/dq_leg on
//   phi = 1/2 sum_r max(0, kLegLimitBand - distance of free leg joint r to its nearest limit)^2
//       + 1/2 max(0, kKneeStretchBand - knee_bend (q_knee - knee_stretched))^2,
// taken through dq_leg = R dq_hip (fit_hip_step). The carriers add it to their own step before
// they damp it (controller.hpp). Without the limit terms the veto only cancels the hips' step into
// a leg limit, no agent learns of it, and the body bends into a stall with the leg's hip yaw and
// roll on their limits. Without the knee's term a low target beside the other foot straightens
// the held knee: at 0.06 rad a hip step of 0.1 mm along the leg turns the knee by 11 mrad, so the
// agents' smallest back and forth turns the knee and the ankle pitch every two or three cycles
// (30 a second). The limit's own band is no help: HRP-2's knee limit lies 0.035 rad past
// straight, so that band starts at 0.065 rad. Only a closed-form leg has the knee's band: its
// longest posture is known from its geometry; any other leg's is not, and gets none.
// The step is cut where, to first order, it would carry the leg more than kLegRequestShare of
// the way to phi's minimum along it. Near the stretch the knee's row of R grows like one over
// the knee's sine, and so does the request's loop gain, kLegLimitRequest |R_knee|^2. At 0.3 rad
// it is already about 2: uncut, the knee overshot by as much as it corrected, and turned every
// cycle at its band's edge for 10-30 cycles.
// Local like the veto: the leg's own joints, the frame handed down to its hip, and the carriers'
// columns of the foot's motion.
inline constexpr double kLegLimitBand = 0.1;      // rad
inline constexpr double kKneeStretchBand = 0.3;   // rad
inline constexpr double kLegLimitRequest = 0.05;  // at most 5 mrad of wanted leg motion a cycle
inline constexpr double kLegRequestShare = 0.5;
void ask_carriers(const Model& model, const Data& data, const Holds& holds, const std::vector<char>& locked,
                  HoldsData& hd);

struct HoldResult {
  bool converged = false;     // the foot is back in place (see restore_hold)
  bool within_range = false;  // every leg joint inside its position limits
  // The largest share of its allowed motion that a leg joint took: |q - q_before| over the least of
  // its speed limit x period and its approach reach on the side it moved to (fit_hip_step).
  double speed_ratio = 0;

  bool ok() const { return converged && within_range && speed_ratio <= 1 + 1e-9; }
};

// The steps the agents allow themselves in this cycle, low[i] <= dq_i <= high[i]
// (AgentData::step_low and step_high: their speed and acceleration limits). The veto keeps every
// hip carrier within them, as the agent's own step would be.
struct CarrierBounds {
  const Eigen::VectorXd& low;
  const Eigen::VectorXd& high;
};

// The leg's answer to the hips' step (the entries of `step` for hold.hips; the leg's entries are
// overwritten). To first order a step dq_hip of the free hip carriers moves the foot by
// J_hip dq_hip, which the free leg joints undo with dq_leg = R dq_hip, R = -J_leg^+ J_hip. That is
// exact only when J_hip dq_hip lies in the range of J_leg: always with six regular free leg
// joints, on a subspace of hip steps with fewer. So the hips' step is projected onto the steps
// whose foot motion the leg can undo (and which also take back, in the directions the leg cannot
// reach, the foot error left by the last cycle), then, as little as it takes, onto those whose
// dq_leg keeps every leg joint within its speed limit and its approach reach, and every carrier
// within `carriers`; what still does not fit is scaled down. The approach reach: a leg joint may
// come nearer a limit in a cycle by at most kApproachRate of its distance to it beyond
// kLimitNearest, and a closed-form leg's knee nearer its stretch by kApproachRate of its distance
// beyond kKneeNearest. The request alone (ask_carriers) does not hold a leg off what pins it: the
// agents' hip steps turned the knee by up to 14 mrad a cycle near its stretch, more than a request
// cut to keep its loop stable takes back, and put a hip yaw or roll exactly on its limit. There
// the exact closure of a step that the veto had fitted to first order took the joint past the
// limit in most cycles; the step was halved, and where halving failed the carriers took their
// steps one at a time, which turned the knee back and forth (12 reversals a second on the worst
// joint). Slowing every leg joint down as it closes on what pins it leaves the exact closure room
// for the second order. Locked joints keep a zero step. The leg's part of `step` is set to its
// predicted dq_leg, where the closure starts from. True when the veto changed the step.
// `linearization` is the leg's, worked out here unless it is current.
inline constexpr double kApproachRate = 0.1;   // of the distance, a cycle
inline constexpr double kLimitNearest = 0.01;  // rad from a limit
inline constexpr double kKneeNearest = 0.1;    // rad from the stretch
bool fit_hip_step(const Model& model, const Data& data, const HoldModel& hold, const std::vector<char>& locked,
                  double period, const CarrierBounds& carriers, LegLinearization& linearization, Eigen::VectorXd& step);

// Moves the free leg joints so that the foot is back in place, updating the leg's frames, and
// says whether the leg could do it within its limits from q_before over one `period`: in closed
// form when the leg has one and all six joints are free (the solution nearest the current angles:
// the one a Newton iteration from there converges to), otherwise by Newton's iteration on the leg's
// Jacobian, from the leg's current angles. Six or more free joints put the foot back to 1e-10 m and rad; fewer put back what they can reach, and the
// rest must stay within a slack of 0.5 mm and 5 mrad (or not grow beyond `before`, the error at
// the start of the cycle): the next cycle's veto takes it back.
HoldResult restore_hold(const Model& model, Data& data, const HoldModel& hold, const HoldError& before,
                        const std::vector<char>& locked, const Eigen::VectorXd& q_before, double period);

// The holds' part of a cycle: moves every joint by `step` (the agents' steps, zero for the legs
// and the locked joints) from the configuration in `data`, and lets every held leg follow. Where
// every leg closes in closed form and none vetoed last cycle, the legs first try the step as it is:
// the veto keeps a leg within its limits and speeds to first order, and the exact closure checks
// them itself. Otherwise, or when that fails, each leg vetoes what it cannot follow
// (fit_hip_step); if the exact closure still fails, the hip carriers' and the legs' step is halved
// up to three times (its second order took a leg joint past a limit that its first order
// reached); if that fails too, the hip carriers take their steps one at a time, each kept only if
// the legs follow it together with those kept before. These tries move only the hip carriers and
// the legs; the other joints take their steps once, after the legs' step is settled. `step` ends
// as what every joint actually did, the legs' closure included; the frames are left current.
void step_holding_feet(const Model& model, const Holds& holds, const std::vector<char>& locked, double period,
                       const CarrierBounds& carriers, Data& data, HoldsData& hd, Eigen::VectorXd& step);

}  // namespace jointly
