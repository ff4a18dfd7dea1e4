// The agents' gains as an optimisation problem (a user problem of problem.hpp).
#pragma once

#include <jointly/evolve/problem.hpp>

namespace jointly {

// The gains of every agent as genes: log10(alpha_target) for each joint, then log10(alpha_com),
// each within [log10_min, log10_max]. Log-scale genes, since useful gains span decades. It owns
// its evaluator (the scenario's episodes; the robot, shared read-only, must outlive it).
// A robot without moving joints has no genes: an InputError.
class GainProblem {
 public:
  GainProblem(Evaluator evaluator, double log10_min = -4.0, double log10_max = 0.0);

  std::size_t dimension() const { return 2 * static_cast<std::size_t>(joints_); }
  double lower() const { return lower_; }
  double upper() const { return upper_; }

  Gains gains(const Genes& genes) const;
  Genes genes(const Gains& gains) const;  // clamped into the bounds
  Evaluation evaluate(const Genes& genes) const;  // thread-safe
  // One task per episode of every individual (episodes differ a lot in length, and small tasks
  // keep every thread busy to the end), aggregated in episode order: the same outcome for any
  // thread count.
  void evaluate_all(std::vector<Individual>& individuals, int threads) const;
  const Evaluator& evaluator() const { return evaluator_; }

 private:
  Evaluator evaluator_;
  int joints_;
  double lower_, upper_;
};

}  // namespace jointly
