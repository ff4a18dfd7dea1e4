// pagmo2's algorithms as an Optimizer (optimizer.hpp). Every pagmo header stays in
// pagmo_optimizer.cpp: this header is all the rest of jointly sees.
//
// Each step() is one generation: one call of the algorithm's evolve() with gen = 1 and, where it
// has one, its memory on (CMA-ES's covariance, PSO's velocities, SaDE's adapted F and CR carry on
// from one call to the next as within one long call). The first population is the start (e.g.
// the default gains' genes, clamped into the bounds) and uniform random genes, drawn from the run
// seed and evaluated in one batch. After that pagmo asks for its evaluations: in batches of the
// whole population where the algorithm takes a batch evaluator (pso_gen, nsga2), one candidate at
// a time otherwise; every candidate goes through Problem::evaluate_all on `threads` threads (for
// the gain problem, one task per episode), so the result does not depend on the thread count.
//
// The budget is a hard limit on evaluations: the one that would exceed it stops the run, part way
// through a generation if need be. The champion is the best individual evaluated so far, kept as
// it was evaluated (a NaN fitness never counts as best; pagmo sees it as +inf), so it is never
// worse than the start. pagmo's algorithm state cannot be written as a checkpoint: a pagmo run
// cannot pause (pausable() is false) and starts again on resume.
//
// Several objectives (`objectives`: two or three fitness kinds, each candidate's
// Evaluation::fitness_by_kind): pagmo's NSGA-II, and front() holds every candidate no other
// evaluated candidate dominates. The champion is still the best `fitness` (the problem's own kind).
#pragma once

#include <jointly/evolve/optimizer.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace jointly {

struct PagmoSettings {
  std::string algorithm = "cmaes";  // one of pagmo_algorithms(), or "nsga2" with several objectives
  int population = 24;
  long evaluations = 1000;  // budget, at least the population
};

// The single-objective algorithms by name: sga, de, sade, pso, pso_gen, cmaes, xnes.
const std::vector<std::string>& pagmo_algorithms();
// "sga, de, ..." for messages.
std::string pagmo_algorithm_list();

// The settings as PagmoOptimizer checks them, before it exists: a known algorithm for the number
// of objectives, a budget of at least the population, a population the algorithm accepts (tried
// by pagmo on a stand-in problem of `dimension` genes, which costs no evaluation). Else an
// InputError naming `where` (a config; empty: none) and the key, optimizer.algorithm or population.
void check_pagmo_settings(const PagmoSettings& settings, std::size_t dimension, std::size_t objectives,
                          const std::string& where);

// Whether a dominates b: no objective worse, one better (lower is better).
bool dominates(const std::vector<double>& a, const std::vector<double>& b);
// The hypervolume the points dominate within the box up to `reference` (pagmo's hypervolume);
// points that do not dominate the reference add nothing. 0 without such points.
double hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& reference);

struct PagmoRun;  // pagmo's algorithm and population and what the run has evaluated (pagmo_optimizer.cpp)

class PagmoOptimizer final : public Optimizer {
 public:
  // Settings check_pagmo_settings() refuses are an InputError; so is a problem that resamples
  // every generation (pagmo keeps its population's fitness from one generation to the next).
  PagmoOptimizer(Problem problem, PagmoSettings settings, std::uint64_t seed, Genes start,
                 std::vector<FitnessKind> objectives = {});
  ~PagmoOptimizer() override;
  PagmoOptimizer(PagmoOptimizer&&) noexcept;  // pagmo's copies of the problem point at the run, which stays put
  PagmoOptimizer& operator=(PagmoOptimizer&&) noexcept;

  std::string name() const override { return "pagmo " + settings_.algorithm; }
  void start(int threads) override;
  bool finished() const override;
  void step(int threads) override;
  const Problem& problem() const override;
  const Individual& champion() const override;
  const std::vector<GenerationRecord>& history() const override { return history_; }
  long budget() const override { return settings_.evaluations; }

  const std::vector<FitnessKind>& objectives() const { return objectives_; }
  // The candidate's objectives (its fitness alone without several objectives).
  std::vector<double> objective_values(const Evaluation& e) const;
  // Every evaluated candidate no other evaluated candidate dominates, the first of equal ones,
  // in order of the first objective (ties: in evaluation order). Empty with one objective.
  std::vector<Individual> front() const;
  // The first individual evaluated: the start, as the run evaluated it (a front's hypervolume
  // reference).
  const Individual& first() const;

 private:
  PagmoSettings settings_;
  std::vector<FitnessKind> objectives_;
  std::unique_ptr<PagmoRun> run_;
  bool done_ = false;
  std::vector<GenerationRecord> history_;
};

}  // namespace jointly
