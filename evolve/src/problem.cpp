#include <jointly/evolve/problem.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

namespace jointly {

GainProblem::GainProblem(const Evaluator& evaluator, double log10_min, double log10_max)
    : evaluator_(evaluator), joints_(evaluator.robot().model.size()), lower_(log10_min), upper_(log10_max) {}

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
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, individuals.size(), [&](std::size_t k) {
      individuals[k].evaluation = problem.evaluate(individuals[k].genes);
    });
  });
}

std::size_t best_index(const std::vector<Individual>& individuals) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < individuals.size(); ++k)
    if (individuals[k].evaluation.fitness < individuals[best].evaluation.fitness) best = k;
  return best;
}

}  // namespace jointly
