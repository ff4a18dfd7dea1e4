// NLopt's global optimisers on the same GainProblem, and a local polish of a champion.
//
// Both return the best individual NLopt evaluated (its genes and its whole Evaluation, kept as
// it was evaluated, never evaluated again), not the point NLopt reports at its end. The budget
// is a hard limit on calls to GainProblem::evaluate(). A NaN fitness never counts as the best
// (NLopt is given +inf for it). NLopt stopping on round-off or a forced stop is not an error:
// the best so far comes back. An exception from an evaluation or from the progress callback
// stops NLopt and comes out unchanged; other NLopt failures are std::runtime_errors naming the
// algorithm.
#pragma once

#include <jointly/evolve/problem.hpp>

#include <cstdint>
#include <functional>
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
Individual nlopt_minimize(const GainProblem& problem, const NloptSettings& settings, std::uint64_t seed,
                          const Genes& start, const NloptProgress& progress = nullptr);

// Local, derivative-free polish of a champion ("bobyqa": LN_BOBYQA, or "sbplx": LN_SBPLX) within
// the same bounds, from the champion's genes with an initial step of a tenth of the gene range;
// returns the better of the champion and the best polished point (ties: the champion). The
// progress callback's best counts the champion from the start. A budget of 0 or less returns the
// champion as it is. An unknown algorithm name is an InputError naming it.
Individual nlopt_polish(const GainProblem& problem, const Individual& champion, const std::string& algorithm,
                        long evaluations, const NloptProgress& progress = nullptr);

}  // namespace jointly
