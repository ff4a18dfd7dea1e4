// NLopt's global optimisers on any Problem, and a local polish of a champion; as functions and as
// Optimizers (optimizer.hpp): NloptOptimizer runs NLopt in one step (NLopt drives its own loop, so
// it cannot pause), Polished wraps any optimiser and polishes its champion once it has finished
// (as pagmo's mbh wraps an algorithm).
//
// Both return the best individual NLopt evaluated (its genes and its whole Evaluation, kept as
// it was evaluated, never evaluated again), not the point NLopt reports at its end. The budget
// is a hard limit on calls to Problem::evaluate(). A NaN fitness never counts as the best
// (NLopt is given +inf for it). NLopt stopping on round-off or a forced stop is not an error:
// the best so far comes back. An exception from an evaluation or from the progress callback
// stops NLopt and comes out unchanged; other NLopt failures are std::runtime_errors naming the
// algorithm.
#pragma once

#include <jointly/evolve/optimizer.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace jointly {

struct NloptSettings {
  std::string algorithm = "esch";  // esch (GN_ESCH), crs2 (GN_CRS2_LM), isres (GN_ISRES): global, derivative-free
  long evaluations = 1000;         // budget, at least 1
  int population = 0;              // NLopt's population size; 0: its default (crs2 needs dimension + 1 or more)
};

// Called after every evaluation with the number made so far (1, 2, ...) and the best fitness so
// far; on the thread that called the optimiser.
using NloptProgress = std::function<void(long evaluations, const Individual& best)>;

// Minimises from `start` (e.g. the default gains' genes; clamped into the bounds). ESCH, CRS2 and
// ISRES (NLopt 2.7) put the start in their initial population and evaluate it first, so the
// result is never worse than the start. Deterministic for a given seed: NLopt's own generator,
// which is per thread, is seeded with it (its 64 bits folded to NLopt's 32; seeds below 2^32
// unchanged). Evaluations run one after another on the calling thread, as NLopt asks.
// An unknown algorithm name, a budget below 1 or a bad population is an InputError naming it.
Individual nlopt_minimize(const Problem& problem, const NloptSettings& settings, std::uint64_t seed,
                          const Genes& start, const NloptProgress& progress = nullptr);

// Local, derivative-free polish of a champion ("bobyqa": LN_BOBYQA, or "sbplx": LN_SBPLX) within
// the same bounds, from the champion's genes with an initial step of a tenth of the gene range;
// returns the better of the champion and the best polished point (ties: the champion). The
// progress callback's best counts the champion from the start. A budget of 0 or less returns the
// champion as it is. An unknown algorithm name is an InputError naming it.
Individual nlopt_polish(const Problem& problem, const Individual& champion, const std::string& algorithm,
                        long evaluations, const NloptProgress& progress = nullptr);

// NLopt's global run with a history record every `record_every` evaluations and at its last,
// so that its runs plot beside the GA's (generation k: the k-th record).
class NloptOptimizer final : public Optimizer {
 public:
  NloptOptimizer(Problem problem, NloptSettings settings, std::uint64_t seed, Genes start, long record_every);

  std::string name() const override { return "NLopt " + settings_.algorithm; }
  void start(int threads) override;
  bool finished() const override { return done_; }
  void step(int threads) override;  // the whole run
  const Problem& problem() const override { return problem_; }
  const Individual& champion() const override { return champion_; }
  const std::vector<GenerationRecord>& history() const override { return history_; }
  long budget() const override { return settings_.evaluations; }

 private:
  Problem problem_;
  NloptSettings settings_;
  std::uint64_t seed_;
  Genes start_;
  long record_every_;
  bool done_ = false;
  Individual champion_;
  std::vector<GenerationRecord> history_;
};

// Any optimiser, then a local polish of its champion as one more step and one more history
// record with the evaluations it really made. Its checkpoint is the inner optimiser's: the
// polish draws nothing, so a resumed run polishes to the same result.
class Polished final : public Optimizer {
 public:
  Polished(std::unique_ptr<Optimizer> inner, std::string algorithm, long evaluations);

  std::string name() const override { return inner_->name() + " + " + algorithm_; }
  void start(int threads) override { inner_->start(threads); }
  bool finished() const override { return polished_; }
  void step(int threads) override;
  const Problem& problem() const override { return inner_->problem(); }
  const Individual& champion() const override { return polished_ ? champion_ : inner_->champion(); }
  const std::vector<GenerationRecord>& history() const override { return polished_ ? history_ : inner_->history(); }
  long budget() const override { return inner_->budget() + evaluations_; }

  bool pausable() const override { return inner_->pausable(); }
  std::string format() const override { return inner_->format(); }
  Json state_json() const override { return inner_->state_json(); }
  void restore(const Json& state, const std::string& where) override { inner_->restore(state, where); }

 private:
  std::unique_ptr<Optimizer> inner_;
  std::string algorithm_;
  long evaluations_;
  bool polished_ = false;
  Individual champion_;
  std::vector<GenerationRecord> history_;
};

}  // namespace jointly
