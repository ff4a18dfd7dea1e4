// Hand speed control (paper, section 5.3): every agent's step is multiplied by a speed
// coefficient so that the hand moves at a desired speed.
//
//   central      one K_s for all agents, recomputed every cycle by eq. 6 from the measured hand
//                speed (the paper's law; a common coefficient, so not distributed);
//   distributed  each agent adapts its own K_s,i from what the messages already give it (the
//                hand's position and velocity, propagated like the target, and its own
//                contribution dP/dq_i dq_i); no agent reads another's K_s,i or step.
//
// The laws, in the log of the coefficients (a coefficient is a scale: the hand's speed is
// proportional to it while no limit is hit, so equal ratios are equal corrections):
//
//   central      ln K_s += kCentralDamping ln(V_des / |v|), kCentralDamping = 1
//                Eq. 6 read as an update: |v| is the speed the last K_s produced, so
//                K_s V_des / |v| is the coefficient that would have produced V_des (deadbeat where
//                |v| is proportional to K_s). A damped update (kCentralDamping = 1/2, meant to halve
//                the response to the hand's cycle-to-cycle jitter) was measured worse on every
//                speed and target of tests/speed_test.cpp (RMS error +25 to +55 %): the jitter
//                comes from the posture (a joint reaching its limit, the held leg's veto), which
//                a slower law only takes longer to make up for.
//   distributed  ln K_s,i += ln(V_des / V'_des) + kDistributedRate ln(V'_des / |v|) min(|w_i| / kFullShare, 1),
//                w_i = (v / |v|) . c_i / (|v| dt), V'_des the desired speed of the last step
//                Agent i's step, hence its contribution c_i to the hand's displacement, is
//                proportional to K_s,i, so d|v| / d ln K_s,i = (v / |v|) . c_i / dt: its share of
//                the hand's speed (the shares of all agents add up to |v|), and w_i is that share
//                as a fraction of |v|. In words: an agent that takes part in the hand's motion by at
//                least kFullShare, either way, applies eq. 6's correction to its own coefficient;
//                one that takes a smaller part applies a part of it in proportion; one that does not
//                move the hand (c_i = 0: the other arm, the head) leaves its coefficient alone. An
//                agent whose step holds the hand back (w_i < 0, typically the balance part) scales
//                with those that carry it, so the hand's motion is scaled as a whole, its target,
//                balance and clearance parts alike, as central mode scales it. The schedule's own
//                change V_des / V'_des (a minimum-jerk profile's rise and fall) is no error of the
//                last step: every agent that moves the hand applies it in full, so the whole motion
//                follows it at once (18 minimum-jerk episodes, docs/cli.md: mean RMS speed error 58 mm/s
//                without it, 17 with it).
//                Why it converges: to first order one update changes ln |v| by
//                sum_i w_i d ln K_s,i = ln(V_des / V'_des) + kDistributedRate ln(V'_des / |v|) G,
//                G = sum_i w_i min(|w_i| / kFullShare, 1), so the log error against the new V_des
//                is the last one, ln(V'_des / |v|), times 1 - kDistributedRate G. Since the w_i add
//                up to 1, 1 - G = sum over the agents with 0 < |w_i| < kFullShare of
//                w_i (1 - |w_i| / kFullShare), each term at most kFullShare / 4 in size:
//                |1 - G| <= n kFullShare / 4 for n such agents, whatever their signs. HRP-2's hand
//                is moved by at most 15 agents (the support leg, the chest, the arm), so with
//                kDistributedRate = 1 the error shrinks by at least 44 % a cycle, however much of
//                the motion the balance part holds back.
//                Weighting by w_i clamped at 0 instead (gradient descent on
//                (ln |v| - ln V_des)^2 / 2, the holding agents left alone) made G = 1 + N-, N- the
//                holding agents' total share: the error grew and flipped sign every cycle once
//                N- > 1, as on a floor target where the balance part and the target part nearly
//                cancel; the agents' coefficients then drifted apart, the hips' to the bound, and
//                the hand stalled. kFullShare = 0.15 was measured best on 60 low targets at 0.05,
//                0.1 and 0.2 m/s (docs/cli.md, "Hand speed"): 0.05 responds to every cycle's jitter;
//                0.2 and more respond too slowly where many agents share the motion (G is
//                1 / (n kFullShare) when n agents carry equal shares below kFullShare), and a
//                single-cycle dip then takes longer to make up.
//
// Both laws are bounded: a coefficient changes by at most a factor kMaxSpeedGainStep per cycle
// and stays within [kMinSpeedGain, kMaxSpeedGain]. A coefficient is not raised while raising it
// cannot act (anti-windup): in distributed mode an agent whose own last step was limited (by its
// speed or position limit, or cut by a held leg's veto) keeps its K_s,i from growing; in central
// mode K_s is not raised while every agent that moves the hand forward is limited.
#pragma once

#include <jointly/core/frame.hpp>
#include <jointly/core/model.hpp>

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

namespace jointly {

// The desired hand speed over an episode.
struct SpeedProfile {
  enum class Shape {
    none,          // no speed control: K_s = 1
    constant,      // `speed` m/s until the target
    minimum_jerk,  // Flash and Hogan's profile from start to target over `duration` s
  };
  enum class Mode { central, distributed };

  Shape shape = Shape::none;
  Mode mode = Mode::central;
  double speed = 0;     // m/s, for constant
  double duration = 0;  // s, for minimum_jerk
};

// Names as files and the command line spell them: "constant", "minimum-jerk"; "central",
// "distributed". nullopt for any other name ("none" is not a name: no profile is none).
std::optional<SpeedProfile::Shape> speed_shape_named(std::string_view name);
std::optional<SpeedProfile::Mode> speed_mode_named(std::string_view name);
std::string_view speed_shape_name(SpeedProfile::Shape shape);
std::string_view speed_mode_name(SpeedProfile::Mode mode);

inline constexpr double kMinSpeedGain = 1e-3;
inline constexpr double kMaxSpeedGain = 1e2;
inline constexpr double kMaxSpeedGainStep = 2;  // per cycle, either way
// s: the time constant at which a hand late on a minimum-jerk schedule closes the rest (commanded_speed)
inline constexpr double kScheduleCatchUp = 0.3;

// The desired hand speed t s into an episode whose hand has `path_length` m to go (the polyline
// from the start to the target). Constant: `speed`. Minimum jerk (Flash and Hogan): the speed of
// x(t) = L (10 tau^3 - 15 tau^4 + 6 tau^5), tau = t / T, that is
// L / T (30 tau^2 - 60 tau^3 + 30 tau^4) for 0 <= tau <= 1 and 0 after: at rest at both ends,
// 1.875 L / T at mid-course, L in all. None: 0.
double desired_speed(const SpeedProfile& profile, double t, double path_length);

// The speed handed to the agents: the profile's desired speed, and after a minimum-jerk schedule's
// end, for a hand that is late, min(to_go / kScheduleCatchUp, 1.875 L / T) (`to_go` what it still
// has to go along the path; the cap is the schedule's own peak speed). The schedule is laid along
// the straight polyline, which the hand's path rarely is, so a hand often arrives late; with the
// profile's 0 after T it was commanded to stop short of the target (the floor target stalled
// 0.24 m short for T = 1 s, 0.11 m for T = 4 s); this closes the rest at a speed that falls with
// the distance, as the schedule's own end does.
double commanded_speed(const SpeedProfile& profile, double t, double path_length, double to_go);

// What the speed law reads and writes in a cycle, allocated once (part of CycleState). Every
// per-agent entry is agent i's own: its update reads nothing else of another agent.
struct SpeedData {
  bool active = false;            // a profile is followed (the gains change)
  SpeedProfile::Mode mode = SpeedProfile::Mode::central;
  double desired = 0;             // m/s: V_des for this cycle's step, handed to every agent like the target
  double previous_desired = 0;    // m/s: V_des of the last step, the one the measured speed comes from
  Eigen::VectorXd gain;           // K_s,i; in central mode all equal K_s
  Eigen::VectorXd asked;          // agent i's last step as it asked for it, before a held leg's veto
  std::vector<Vec3> contribution; // c_i = dP/dq_i dq_i of agent i's last step (world frame, m)
  // How many times larger agent i's last step could have been within its speed and position
  // limits and the veto (1: it was limited; infinite for a zero step).
  std::vector<double> headroom;
  bool saturated = false;         // the desired speed is out of reach this cycle (see speed_out_of_reach)

  bool limited(std::size_t i) const { return headroom[i] <= 1 + 1e-9; }
};

SpeedData make_speed_data(const Model& model);

// Agent i's share of the hand's speed, d|v| / d ln K_s,i = (v / |v|) . c_i / dt (m/s); 0 when
// the hand does not move.
double speed_share(const Vec3& hand_velocity, const Vec3& contribution, double period);

// What every agent's law reads of the shared hand velocity and desired speed, worked out once per
// cycle like the direction to the target (share() in agents.hpp): the share fraction
// w_i = c_i . per_contribution, and ln(V_des / |v|).
struct SpeedSignal {
  double measured = 0;             // |v|, m/s
  Vec3 per_contribution = Vec3::Zero();  // v / (|v|^2 dt); zero when the hand does not move
  double log_ratio = 0;            // ln(V_des / |v|), bounded
  // ln(V_des / V_des of the last step): the part of log_ratio that is the schedule's own change,
  // not an error of the last step; 0 from or to a standstill.
  double log_schedule = 0;
};

SpeedSignal speed_signal(const Vec3& hand_velocity, double desired, double previous_desired, double period);

// Eq. 6 as an update (see the top of this file): K_s after a cycle at hand speed `measured`.
// `may_raise` false keeps it from growing.
double central_speed_gain(double gain, const SpeedSignal& signal, bool may_raise);

// Agent i's own update of K_s,i (see the top of this file), from the shared signal and its own
// gain, contribution and limit flag only.
double agent_speed_gain(double gain, const Vec3& contribution, bool limited, const SpeedSignal& signal);

// Whether some agent that moves the hand forward (positive share) could still take a larger step.
bool hand_can_speed_up(const SpeedData& speed, const SpeedSignal& signal);

// The hand is slower than desired, and would still be with every coefficient at its bound: to
// first order, sum_i s_i x (for s_i > 0: how much agent i's step could grow, by its coefficient
// up to kMaxSpeedGain and its step up to its limits; for s_i < 0: kMinSpeedGain / K_s,i) stays
// below the desired speed, s_i the agents' shares. A diagnostic over every agent, read by the
// episode (and by central mode), never by an agent's own law.
bool speed_out_of_reach(const SpeedData& speed, const SpeedSignal& signal);

}  // namespace jointly
