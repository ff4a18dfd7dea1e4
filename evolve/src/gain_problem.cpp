#include <jointly/evolve/gain_problem.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace jointly {

GainProblem::GainProblem(Evaluator evaluator, double log10_min, double log10_max)
    : evaluator_(std::move(evaluator)), joints_(evaluator_.robot().model.size()), lower_(log10_min), upper_(log10_max) {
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

}  // namespace jointly
