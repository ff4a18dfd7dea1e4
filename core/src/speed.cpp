#include <jointly/core/speed.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace jointly {
namespace {

// The laws' rates (see speed.hpp): the share of eq. 6's log correction taken per cycle, and the
// share of the hand's speed, either way, from which a distributed agent takes the whole of it.
constexpr double kCentralDamping = 1;
constexpr double kDistributedRate = 1;
constexpr double kFullShare = 0.15;

// Below this a speed (m/s) is treated as zero: the hand does not move, or is not wanted to.
constexpr double kStill = 1e-9;

// ln(desired / measured), finite when either is zero: a coefficient's change is bounded anyway.
double log_speed_ratio(double measured, double desired) {
  if (measured < kStill && desired < kStill) return 0;
  const double bound = std::log(kMaxSpeedGain / kMinSpeedGain);
  return std::clamp(std::log(std::max(desired, kStill) / std::max(measured, kStill)), -bound, bound);
}

// The largest change of a coefficient's log in a cycle, ln kMaxSpeedGainStep.
static_assert(kMaxSpeedGainStep == 2, "kLogMaxStep and exp_within_a_factor_of_two are for a factor 2");
constexpr double kLogMaxStep = std::numbers::ln2;

// gain x exp(log_step), the step bounded by kMaxSpeedGainStep, the result by the gain's range.
double scaled_gain(double gain, double log_step) {
  return std::clamp(gain * std::exp(std::clamp(log_step, -kLogMaxStep, kLogMaxStep)), kMinSpeedGain, kMaxSpeedGain);
}

// exp(x) for |x| <= ln 2 (a coefficient's step) by its (3,3) Pade approximant: within 8e-7 of it
// there, increasing, and no library call in the agents' loop (std::exp for each agent that moves
// the hand took a third of the distributed law's time).
double exp_within_a_factor_of_two(double x) {
  const double x2 = x * x;
  const double odd = x * (60 + x2), even = 120 + 12 * x2;
  return (even + odd) / (even - odd);
}

}  // namespace

std::optional<SpeedProfile::Shape> speed_shape_named(std::string_view name) {
  if (name == "none") return SpeedProfile::Shape::none;
  if (name == "constant") return SpeedProfile::Shape::constant;
  if (name == "minimum_jerk") return SpeedProfile::Shape::minimum_jerk;
  return std::nullopt;
}

std::optional<SpeedProfile::Mode> speed_mode_named(std::string_view name) {
  if (name == "central") return SpeedProfile::Mode::central;
  if (name == "distributed") return SpeedProfile::Mode::distributed;
  return std::nullopt;
}

std::string_view speed_shape_name(SpeedProfile::Shape shape) {
  switch (shape) {
    case SpeedProfile::Shape::none: return "none";
    case SpeedProfile::Shape::constant: return "constant";
    case SpeedProfile::Shape::minimum_jerk: return "minimum_jerk";
  }
  return "unknown";
}

std::string_view speed_mode_name(SpeedProfile::Mode mode) {
  return mode == SpeedProfile::Mode::central ? "central" : "distributed";
}

double desired_speed(const SpeedProfile& profile, double t, double path_length) {
  switch (profile.shape) {
    case SpeedProfile::Shape::none: return 0;
    case SpeedProfile::Shape::constant: return profile.speed;
    case SpeedProfile::Shape::minimum_jerk: {
      const double tau = t / profile.duration;
      if (tau < 0 || tau > 1) return 0;
      const double tau2 = tau * tau;
      return path_length / profile.duration * 30 * tau2 * (1 - 2 * tau + tau2);
    }
  }
  return 0;
}

double commanded_speed(const SpeedProfile& profile, double t, double path_length, double to_go) {
  if (profile.shape != SpeedProfile::Shape::minimum_jerk || t < profile.duration) return desired_speed(profile, t, path_length);
  const double peak = 1.875 * path_length / profile.duration;
  return std::min(to_go / kScheduleCatchUp, peak);
}

SpeedData make_speed_data(const Model& model) {
  const auto n = static_cast<std::size_t>(model.size());
  return {false,
          SpeedProfile::Mode::central,
          0,
          0,
          Eigen::VectorXd::Ones(model.size()),
          Eigen::VectorXd::Zero(model.size()),
          std::vector<Vec3>(n, Vec3::Zero()),
          std::vector<double>(n, std::numeric_limits<double>::infinity()),
          false};
}

double speed_share(const Vec3& hand_velocity, const Vec3& contribution, double period) {
  const double speed = hand_velocity.norm();
  return speed < kStill ? 0.0 : hand_velocity.dot(contribution) / (speed * period);
}

SpeedSignal speed_signal(const Vec3& hand_velocity, double desired, double previous_desired, double period) {
  const double measured = hand_velocity.norm();
  const double log_ratio = log_speed_ratio(measured, desired);
  const double log_schedule =
      desired < kStill || previous_desired < kStill ? 0.0 : log_speed_ratio(previous_desired, desired);
  return {measured,
          measured < kStill ? Vec3::Zero() : Vec3(hand_velocity / (measured * measured * period)),
          log_ratio,
          log_schedule};
}

double central_speed_gain(double gain, const SpeedSignal& signal, bool may_raise) {
  const double log_step = kCentralDamping * signal.log_ratio;
  return scaled_gain(gain, may_raise ? log_step : std::min(log_step, 0.0));
}

double agent_speed_gain(double gain, const Vec3& contribution, bool limited, const SpeedSignal& signal) {
  // No direction when the hand does not move: no agent can tell its share. An agent that holds
  // the hand back (negative share) scales with the others, so that the hand's motion is scaled
  // as a whole.
  const double weight = std::min(std::abs(contribution.dot(signal.per_contribution)) / kFullShare, 1.0);
  if (weight == 0) return gain;
  const double log_step = std::clamp(signal.log_schedule + kDistributedRate * weight * (signal.log_ratio - signal.log_schedule),
                                     -kLogMaxStep, kLogMaxStep);
  return std::clamp(gain * exp_within_a_factor_of_two(limited ? std::min(log_step, 0.0) : log_step), kMinSpeedGain,
                    kMaxSpeedGain);
}

bool hand_can_speed_up(const SpeedData& speed, const SpeedSignal& signal) {
  for (std::size_t i = 0; i < speed.contribution.size(); ++i)
    if (speed.contribution[i].dot(signal.per_contribution) > 0 && !speed.limited(i)) return true;
  return false;
}

bool speed_out_of_reach(const SpeedData& speed, const SpeedSignal& signal) {
  if (signal.measured >= speed.desired) return false;
  double reachable = 0;
  for (std::size_t i = 0; i < speed.contribution.size(); ++i) {
    const double share = signal.measured * speed.contribution[i].dot(signal.per_contribution);
    const double gain = speed.gain[static_cast<Eigen::Index>(i)];
    if (share > 0) reachable += share * std::min(kMaxSpeedGain / gain, speed.headroom[i]);
    if (share < 0) reachable += share * kMinSpeedGain / gain;
  }
  return reachable < speed.desired;
}

}  // namespace jointly
