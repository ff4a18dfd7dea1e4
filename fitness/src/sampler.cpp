#include <jointly/fitness/sampler.hpp>

#include <jointly/core/error.hpp>
#include <jointly/fitness/reachability.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace jointly {
namespace {

std::mt19937_64 generator(std::uint64_t seed, std::uint64_t stream, std::uint64_t purpose) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stream),
                    static_cast<std::uint32_t>(stream >> 32), static_cast<std::uint32_t>(purpose)};
  return std::mt19937_64(seq);
}

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// A random posture with the held legs closed on their feet; false when a leg cannot close.
bool draw_posture(const Robot& robot, const Controller& stance, const Eigen::VectorXd& q0, std::mt19937_64& rng,
                  Eigen::VectorXd& q) {
  const Model& model = robot.model;
  q = q0;
  for (int i = 0; i < model.size(); ++i) {
    if (stance.holds.held[i]) continue;
    const JointModel& j = model.joints[i];
    q[i] = j.lower < j.upper ? uniform(rng, j.lower, j.upper) : j.lower;
  }
  Data data = make_data(model);
  set_configuration(model, data, q);
  forward_kinematics(model, data);
  const std::vector<char> none(model.size(), 0);
  constexpr double kNoSpeedLimit = 1e9;  // s: a posture, not a motion
  for (const HoldModel& foot : stance.holds.feet)
    if (!restore_hold(model, data, foot, {}, none, data.q, kNoSpeedLimit).ok()) return false;
  q = data.q;
  return true;
}

}  // namespace

std::vector<SampledTarget> sample_targets(const Robot& robot, const Eigen::VectorXd& q0, const Vec3& low, const Vec3& high,
                                          int count, std::uint64_t seed, std::uint64_t stream) {
  const Controller stance = stance_controller(robot, q0, robot.default_gains);
  std::mt19937_64 rng = generator(seed, stream, 0);
  OracleOptions judge;
  judge.support_margin = kSupportMargin;
  std::vector<SampledTarget> targets;
  Data data = make_data(robot.model);
  for (int t = 0; t < count; ++t) {
    for (int draw = 0;; ++draw) {
      if (draw == kMaxDraws)
        throw std::runtime_error("sampler: no posture put the hand in the workspace box in " + std::to_string(kMaxDraws) + " draws");
      Eigen::VectorXd q;
      if (!draw_posture(robot, stance, q0, rng, q)) continue;
      set_configuration(robot.model, data, q);
      forward_kinematics(robot.model, data);
      const Vec3 hand = world_point(robot.model, data, robot.hand);
      if ((hand.array() < low.array()).any() || (hand.array() > high.array()).any()) continue;
      if (!check_posture(robot, q0, {}, q, hand).feasible(judge)) continue;
      targets.push_back({hand, q});
      break;
    }
  }
  return targets;
}

std::vector<EpisodeSpec> sampled_episodes(const Robot& robot, const Eigen::VectorXd& q0, const Scenario& scenario,
                                          std::uint64_t seed, std::uint64_t stream) {
  const SampleSpec& s = scenario.sample;
  std::vector<EpisodeSpec> episodes;
  if (s.targets == 0) return episodes;
  std::vector<int> pool = joint_indices(robot, s.pool, key_path(scenario.source, "sample.failures.pool"));
  if (s.pool.empty()) {
    const Controller stance = stance_controller(robot, q0, robot.default_gains);
    for (int i = 0; i < robot.model.size(); ++i)
      if (!stance.holds.held[i]) pool.push_back(i);
  }
  if (static_cast<std::size_t>(s.failures_max) > pool.size())
    throw InputError(key_path(scenario.source, "sample.failures.count") + ": up to " + std::to_string(s.failures_max) +
                     " failures from a pool of " + std::to_string(pool.size()) + " joints");
  std::mt19937_64 rng = generator(seed, stream, 1);
  for (const SampledTarget& t : sample_targets(robot, q0, s.low, s.high, s.targets, seed, stream)) {
    const int k = std::uniform_int_distribution<int>(s.failures_min, s.failures_max)(rng);
    std::vector<int> shuffled = pool;  // the first k of a partial Fisher-Yates shuffle
    for (int i = 0; i < k; ++i) std::swap(shuffled[i], shuffled[std::uniform_int_distribution<std::size_t>(i, shuffled.size() - 1)(rng)]);
    std::vector<int> failed(shuffled.begin(), shuffled.begin() + k);
    std::sort(failed.begin(), failed.end());
    Task task = point_task(t.target);
    task.speed = scenario.speed;
    episodes.push_back({std::move(task), std::move(failed)});
  }
  return episodes;
}

}  // namespace jointly
