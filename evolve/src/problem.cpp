#include <jointly/evolve/problem.hpp>

#include <jointly/core/error.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

namespace jointly {

GainProblem::GainProblem(const Evaluator& evaluator, double log10_min, double log10_max)
    : evaluator_(evaluator), joints_(evaluator.robot().model.size()), lower_(log10_min), upper_(log10_max) {
  // No genes: the optimisers have nothing to search (NLopt refuses a problem of dimension 0).
  if (joints_ == 0) throw InputError(evaluator.robot().model.name + ": the robot has no moving joints, so no gains to evolve");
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

void evaluate_all(const GainProblem& problem, std::vector<Individual>& individuals, int threads) {
  // One task per episode of every candidate: episodes differ a lot in length (one stalls early,
  // another runs to the cycle limit), and small tasks keep both threads busy to the end. Each
  // candidate's results are then aggregated in episode order, whatever ran where.
  const Evaluator& evaluator = problem.evaluator();
  const std::size_t episodes = evaluator.episodes().size();
  std::vector<Gains> gains;
  for (const Individual& i : individuals) gains.push_back(problem.gains(i.genes));
  std::vector<std::vector<EpisodeResult>> results(individuals.size(), std::vector<EpisodeResult>(episodes));
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, individuals.size() * episodes, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t t = range.begin(); t != range.end(); ++t)
                          results[t / episodes][t % episodes] =
                              evaluator.run(gains[t / episodes], evaluator.episodes()[t % episodes]);
                      },
                      tbb::simple_partitioner());
  });
  for (std::size_t k = 0; k < individuals.size(); ++k) individuals[k].evaluation = evaluator.aggregate(results[k]);
}

std::size_t best_index(const std::vector<Individual>& individuals) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < individuals.size(); ++k)
    if (individuals[k].evaluation.fitness < individuals[best].evaluation.fitness) best = k;
  return best;
}

}  // namespace jointly
