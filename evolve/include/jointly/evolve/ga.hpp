// A real-coded genetic algorithm: tournament selection, blend crossover (BLX-0.5), Gaussian
// mutation, elitism. Its whole state is a value (GaState) that a checkpoint holds, so a resumed
// run continues to exactly the result of an uninterrupted one. All random draws are made by the
// calling thread, in a fixed order; only evaluation runs in parallel.
//
// On a problem that resamples (problem.hpp), generation g's children and the elites are all
// evaluated on generation g's episodes: every candidate of a generation meets the same ones, and
// an elite's fitness is what it scores on them, not on the episodes it survived.
#pragma once

#include <jointly/evolve/optimizer.hpp>

#include <cstdint>
#include <random>
#include <vector>

namespace jointly {

struct GaSettings {
  int population = 24;
  int generations = 30;
  int tournament = 3;
  int elites = 2;
  double crossover_rate = 0.9;
  // Mutation defaults from a sweep on the HRP-2 energy problem (docs/performance.md: the GA next to pagmo2).
  double mutation_rate = 0.3;    // per gene
  double mutation_sigma = 0.07;  // standard deviation, as a fraction of the gene range
  long max_evaluations = 0;      // stop once this many were made; 0: no limit
  int stall_generations = 0;     // stop after this many generations without a better champion; 0: never
};

struct GaState {
  int generation = 0;  // generations completed after the initial population
  long evaluations = 0;
  int stalled = 0;
  std::mt19937_64 rng;
  std::vector<Individual> population;  // evaluated, the champion first
  std::vector<GenerationRecord> history;
};

inline constexpr const char* kGaCheckpointFormat = "jointly-ga-checkpoint-1";

class Ga final : public Optimizer {
 public:
  // `seeds` (e.g. the default gains' genes) open the first population, uniform random genes
  // fill the rest.
  Ga(Problem problem, GaSettings settings, std::uint64_t seed, std::vector<Genes> seeds = {});

  std::string name() const override { return "GA"; }
  void start(int threads) override;
  bool finished() const override;
  // Selection, crossover, mutation, evaluation of the children (and of the elites when the
  // problem resamples), elitism.
  void step(int threads) override;

  const Problem& problem() const override { return problem_; }
  const Individual& champion() const override { return state_.population.front(); }
  const std::vector<GenerationRecord>& history() const override { return state_.history; }
  long budget() const override;
  const GaState& state() const { return state_; }
  // The best `count` of `arrivals` (individuals evaluated elsewhere on the same problem, such as
  // another island's) replace the worst of the population, which stays sorted; how many did.
  int immigrate(std::vector<Individual> arrivals, int count);
  const GaSettings& settings() const { return settings_; }

  bool pausable() const override { return true; }
  std::string format() const override { return kGaCheckpointFormat; }
  Json state_json() const override;
  // A state this run could have reached: generation at most settings.generations, the
  // evaluation count of that generation, settings.population individuals sorted by fitness, each
  // with problem.dimension() genes within the bounds, one history record per generation.
  void restore(const Json& state, const std::string& where) override;

 private:
  // Evaluations made once `generation` generations are done.
  long evaluations_after(long generation) const;

  Problem problem_;
  GaSettings settings_;
  std::uint64_t seed_;
  std::vector<Genes> seeds_;
  GaState state_;
};

// The state as Ga::state_json() writes it: every key there, of its type, every number finite.
Json ga_state_json(const GaState& state);
GaState ga_state_from_json(const Json& json, const std::string& where);

}  // namespace jointly
