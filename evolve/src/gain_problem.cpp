#include <jointly/evolve/gain_problem.hpp>

#include <jointly/core/error.hpp>
#include <jointly/fitness/sampler.hpp>

#include <algorithm>
#include <cmath>

namespace jointly {

GainProblem::GainProblem(Evaluator evaluator, double log10_min, double log10_max, std::uint64_t seed)
    : evaluator_(std::move(evaluator)), seed_(seed), joints_(evaluator_.robot().model.size()), lower_(log10_min), upper_(log10_max) {
  // No genes: the optimisers have nothing to search (NLopt refuses a problem of dimension 0).
  if (joints_ == 0) throw InputError(evaluator_.robot().model.name + ": the robot has no moving joints, so no gains to evolve");
}

Gains GainProblem::gains(const Genes& genes) const {
  Gains g{Eigen::VectorXd(joints_), Eigen::VectorXd(joints_)};
  for (int i = 0; i < joints_; ++i) {
    g.alpha_target[i] = std::pow(10.0, genes[i]);
    g.alpha_com[i] = std::pow(10.0, genes[joints_ + i]);
  }
  return g;
}

Genes GainProblem::genes(const Gains& gains) const {
  Genes genes(dimension());
  auto gene = [&](double alpha) { return std::clamp(std::log10(std::max(alpha, 1e-300)), lower_, upper_); };
  for (int i = 0; i < joints_; ++i) {
    genes[i] = gene(gains.alpha_target[i]);
    genes[joints_ + i] = gene(gains.alpha_com[i]);
  }
  return genes;
}

bool GainProblem::resamples() const {
  const SampleSpec& s = evaluator_.scenario().sample;
  return s.targets > 0 && s.per_generation;
}

void GainProblem::draw(long generation) {
  const SampleSpec& s = evaluator_.scenario().sample;
  const long stream = s.per_generation ? generation : 0;
  if (s.targets == 0 || stream == drawn_) return;
  evaluator_.set_sampled_episodes(
      sampled_episodes(evaluator_.robot(), evaluator_.start_posture(), evaluator_.scenario(), seed_, static_cast<std::uint64_t>(stream)));
  drawn_ = stream;
}

Evaluation GainProblem::evaluate(const Genes& genes) const { return evaluator_.evaluate(gains(genes)); }

void GainProblem::evaluate_all(std::vector<Individual>& individuals, int threads) const {
  const std::vector<EpisodeSpec>& episodes = evaluator_.episodes();
  const std::size_t n = episodes.size();
  std::vector<Gains> gains;
  for (const Individual& i : individuals) gains.push_back(this->gains(i.genes));
  std::vector<std::vector<EpisodeResult>> results(individuals.size(), std::vector<EpisodeResult>(n));
  parallel_for_each_index(individuals.size() * n, threads,
                          [&](std::size_t t) { results[t / n][t % n] = evaluator_.run(gains[t / n], episodes[t % n]); });
  for (std::size_t k = 0; k < individuals.size(); ++k) individuals[k].evaluation = evaluator_.aggregate(results[k]);
}

bool has_heldout(const Scenario& scenario) { return !scenario.heldout.empty() || scenario.sample.targets > 0; }

Evaluator heldout_evaluator(const Robot& robot, const Scenario& scenario, FitnessKind kind, std::uint64_t seed,
                            const ChatterBounds& bounds) {
  Scenario judge;
  if (!scenario.heldout.empty()) {
    judge = load_scenario(scenario.heldout);
  } else {  // the training scenario's stance and episode options, with no fixed episodes
    judge = scenario;
    judge.targets.clear();
    judge.tasks.clear();
    judge.failure_sets.clear();
  }
  judge.sample = scenario.sample;
  judge.sample.targets = scenario.sample.heldout_targets;
  Evaluator evaluator(robot, judge, kind, bounds);
  evaluator.set_sampled_episodes(sampled_episodes(robot, evaluator.start_posture(), judge, seed, kHeldoutStream));
  return evaluator;
}

}  // namespace jointly
