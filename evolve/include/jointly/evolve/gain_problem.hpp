// The agents' gains as an optimisation problem (a user problem of problem.hpp).
#pragma once

#include <jointly/evolve/problem.hpp>

#include <cstdint>

namespace jointly {

// The gains of every agent as genes: log10(alpha_target) for each joint, then log10(alpha_com),
// each within [log10_min, log10_max]. Log-scale genes, since useful gains span decades. It owns
// its evaluator (the scenario's episodes; the robot, shared read-only, must outlive it).
// A robot without moving joints has no genes: an InputError.
//
// When the scenario has a "sample" block, draw(g) puts generation g's sampled episodes (from
// `seed` and g; with "resample": "never", from `seed` alone) after its fixed ones.
class GainProblem {
 public:
  GainProblem(Evaluator evaluator, double log10_min = -4.0, double log10_max = 0.0, std::uint64_t seed = 1);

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

  bool resamples() const;
  void draw(long generation);

 private:
  Evaluator evaluator_;
  std::uint64_t seed_;
  long drawn_ = -1;  // the stream of the sampled episodes in the evaluator
  int joints_;
  double lower_, upper_;
};

// What judges a run's champion on episodes it never trained on: the scenario's "heldout" file's
// episodes, then the sample block's heldout_targets sampled targets, from kHeldoutStream (a stream
// no generation draws), scored as the training episodes are (kind and chatter bounds). False when
// the scenario has neither.
bool has_heldout(const Scenario& scenario);
Evaluator heldout_evaluator(const Robot& robot, const Scenario& scenario, FitnessKind kind, std::uint64_t seed,
                            const ChatterBounds& bounds = {});

}  // namespace jointly
