// NLopt's global optimisers on the same GainProblem, and a local polish of a champion.
#pragma once

#include <jointly/evolve/problem.hpp>

#include <cstdint>
#include <functional>
#include <string>

namespace jointly {

struct NloptSettings {
  std::string algorithm = "esch";  // esch, crs2, isres (global, derivative-free)
  long evaluations = 1000;         // budget
  int population = 0;              // NLopt's population size; 0: its default
};

// Called after every evaluation with the number made so far and the best fitness so far.
using NloptProgress = std::function<void(long evaluations, double best)>;

// Minimises from `start` (e.g. the default gains' genes). Deterministic for a given seed
// (NLopt's own generator is seeded with it); evaluations run one after another, as NLopt asks.
// An unknown algorithm name is an InputError naming it.
Individual nlopt_minimize(const GainProblem& problem, const NloptSettings& settings, std::uint64_t seed,
                          const Genes& start, const NloptProgress& progress = nullptr);

// Local, derivative-free polish of a champion ("bobyqa" or "sbplx") within the same bounds;
// returns the better of the champion and the polished point.
Individual nlopt_polish(const GainProblem& problem, const Individual& champion, const std::string& algorithm,
                        long evaluations, const NloptProgress& progress = nullptr);

}  // namespace jointly
