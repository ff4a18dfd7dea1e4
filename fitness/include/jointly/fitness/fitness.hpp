// Fitness of a set of gains on a scenario (lower is better).
//
// Each episode scores its metric (time in s, hand distance in m, energy in J, deviation, the mean
// path deviation in m, chatter in joint reversals per second, or the speed tracking error in m/s)
// when the hand reached the target, capped at kReachedCap; an episode that did not reach (fell,
// stalled, hit the cycle limit, collided with an obstacle or with itself) scores kMissPenalty +
// kMissPerMetre x its final distance in m: a collision is a failure, like a fall. The fitness is
// the mean score over the scenario's episodes, so with up to 1000 episodes any candidate that
// reaches everywhere beats any candidate that misses once; among those that miss, fewer misses
// and closer misses are better. Under chatter bounds (ChatterBounds), a reached episode beyond
// them scores between every reached episode within them and every miss.
#pragma once

#include <jointly/fitness/metrics.hpp>
#include <jointly/fitness/scenario.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace jointly {

enum class FitnessKind { time, distance, energy, deviation, chatter, speed_error };
inline constexpr std::array kFitnessKinds = {FitnessKind::time,      FitnessKind::distance, FitnessKind::energy,
                                             FitnessKind::deviation, FitnessKind::chatter,  FitnessKind::speed_error};

inline constexpr double kReachedCap = 1e5;
inline constexpr double kMissPenalty = 1e8;
inline constexpr double kMissPerMetre = 1e5;

FitnessKind fitness_kind(const std::string& name, const std::string& where);
std::string_view fitness_name(FitnessKind kind);
double metric_of(const MotionMetrics& m, FitnessKind kind);

struct EpisodeResult {
  Outcome outcome = Outcome::cycle_limit;
  double final_distance = 0;
  MotionMetrics metrics;
  // m, the smallest clearance of the episode, to an obstacle or between the robot's own bodies
  // (infinity: nothing measured). Not a MotionMetrics field: it aggregates by its minimum, not
  // by a mean.
  double min_clearance = std::numeric_limits<double>::infinity();
  WorstReversingJoint worst_joint{};  // an initialiser, so that brace-initialised results may leave it out
};

// The smoothness goal's bounds on joint chatter, in reversals per joint per second: the mean over
// the joints (MotionMetrics::chatter) and the worst joint (chatter_worst_joint). A run may hold its
// reached episodes to them (the run config's "chatter_bounds"). Nothing in time, distance or energy
// counts a reversal, so without them the champions of the time and obstacle presets turned their
// joints 1-2 times a second on average and up to 18 times on one joint.
struct ChatterBounds {
  double mean = std::numeric_limits<double>::infinity();
  double worst_joint = std::numeric_limits<double>::infinity();
  // How far beyond the bounds an episode's chatter is, each as a share of its bound, summed: 0 within.
  double excess(const MotionMetrics& m) const;
  bool any() const { return std::isfinite(mean) || std::isfinite(worst_joint); }
};

// Under chatter bounds a reached episode within them scores its metric capped at kSmoothCap, and
// one beyond them kSmoothCap + (kReachedCap - kSmoothCap) x e / (1 + e), e its excess: after every
// reach within them, still within kReachedCap, so that reaching everywhere still beats any miss.
inline constexpr double kSmoothCap = kReachedCap / 2;

double episode_score(const EpisodeResult& result, FitnessKind kind, const ChatterBounds& bounds = {});

struct Evaluation {
  double fitness = 0;  // mean episode score under the evaluator's fitness
  double worst = 0;    // largest episode score under it
  int episodes = 0;
  int reached = 0;
  MotionMetrics mean;     // every metric, averaged over all episodes
  MotionMetrics largest;  // every metric's largest value over the episodes
  int collided = 0;       // episodes that ended collided (scored as misses)
  double min_clearance = std::numeric_limits<double>::infinity();  // m, the smallest over the episodes
  std::array<double, kFitnessKinds.size()> fitness_by_kind{};  // the mean score under each kind, in kFitnessKinds' order
};

// Runs the scenario's episodes for given gains. Thread-safe: evaluate() only reads the evaluator.
// The robot, shared read-only, must outlive it.
class Evaluator {
 public:
  Evaluator(const Robot& robot, Scenario scenario, FitnessKind kind, ChatterBounds bounds = {});

  const Robot& robot() const { return robot_; }
  const Scenario& scenario() const { return scenario_; }
  FitnessKind kind() const { return kind_; }

  // The scenario's fixed episodes, then the sampled ones of the last set_sampled_episodes().
  const std::vector<EpisodeSpec>& episodes() const { return episodes_; }
  void set_sampled_episodes(const std::vector<EpisodeSpec>& sampled);
  const Eigen::VectorXd& start_posture() const { return q0_; }
  EpisodeResult run(const Gains& gains, const EpisodeSpec& episode) const;
  // The scenario's episodes one after another, then aggregate().
  Evaluation evaluate(const Gains& gains) const;
  // Scores and means of one candidate's episodes, given in the order of episodes().
  Evaluation aggregate(const std::vector<EpisodeResult>& results) const;

 private:
  const Robot& robot_;
  Scenario scenario_;
  FitnessKind kind_;
  ChatterBounds bounds_;
  std::vector<EpisodeSpec> episodes_;
  std::size_t fixed_episodes_;
  Eigen::VectorXd q0_;
  Controller stance_;  // standing at q0 with the default gains, built once
};

Json metrics_json(const MotionMetrics& m);
// Adds {"chatter_worst_joint_name": its name, "chatter_worst_joint_reversals": n}; the name only
// where a joint reversed (as put_collisions() leaves out what was not measured).
void put_worst_reversing_joint(Json& j, const Model& model, const WorstReversingJoint& w);
// The inverse of metrics_json: every key required, every number finite; `where` names the object.
MotionMetrics metrics_from_json(const Json& j, const std::string& where);
// {"time": f, "distance": f, "energy": f, "deviation": f, "chatter": f, "speed_error": f}: the
// fitness under each kind.
Json fitness_by_kind_json(const Evaluation& e);
// Adds {"collided": n, "min_clearance_m": d} to an evaluation's JSON; the clearance only where one
// was measured (JSON has no infinity).
void put_collisions(Json& j, const Evaluation& e);
// The inverse: both keys optional (absent: none collided, nothing measured), `where` names `j`.
void read_collisions(const Json& j, const std::string& where, Evaluation& e);

}  // namespace jointly
