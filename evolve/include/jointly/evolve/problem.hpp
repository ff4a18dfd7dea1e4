// The optimisation problem, kept apart from the optimisers (pagmo2's problem / algorithm /
// population split): a fixed-size vector of genes within bounds and a fitness to minimise.
#pragma once

#include <jointly/fitness/fitness.hpp>

#include <vector>

namespace jointly {

using Genes = std::vector<double>;

// The gains of every agent as genes: log10(alpha_target) for each joint, then log10(alpha_com),
// each within [log10_min, log10_max]. Log-scale genes, since useful gains span decades.
// A robot without moving joints has no genes: an InputError.
class GainProblem {
 public:
  GainProblem(const Evaluator& evaluator, double log10_min = -4.0, double log10_max = 0.0);

  std::size_t dimension() const { return 2 * static_cast<std::size_t>(joints_); }
  double lower() const { return lower_; }
  double upper() const { return upper_; }

  Gains gains(const Genes& genes) const;
  Genes genes(const Gains& gains) const;  // clamped into the bounds
  Evaluation evaluate(const Genes& genes) const;  // thread-safe
  const Evaluator& evaluator() const { return evaluator_; }

 private:
  const Evaluator& evaluator_;
  int joints_;
  double lower_, upper_;
};

struct Individual {
  Genes genes;
  Evaluation evaluation;
};

// Evaluates every individual on `threads` threads (TBB). Each result depends only on its
// individual's genes, so the outcome is the same for any thread count.
void evaluate_all(const GainProblem& problem, std::vector<Individual>& individuals, int threads);

// Index of the best (lowest fitness; ties to the lowest index).
std::size_t best_index(const std::vector<Individual>& individuals);

}  // namespace jointly
