// A real-coded genetic algorithm: tournament selection, blend crossover (BLX-0.5), Gaussian
// mutation, elitism. Its whole state is a value (GaState) that a checkpoint holds, so a resumed
// run continues to exactly the result of an uninterrupted one. All random draws are made by the
// calling thread, in a fixed order; only evaluation runs in parallel.
#pragma once

#include <jointly/evolve/problem.hpp>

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
  // Mutation defaults from a sweep on the HRP-2 energy problem (README: Evolving the gains).
  double mutation_rate = 0.3;    // per gene
  double mutation_sigma = 0.07;  // standard deviation, as a fraction of the gene range
  long max_evaluations = 0;      // stop once this many were made; 0: no limit
  int stall_generations = 0;     // stop after this many generations without a better champion; 0: never
};

struct GenerationRecord {
  int generation = 0;
  long evaluations = 0;
  double best = 0;
  double mean = 0;
  Evaluation champion;
};

struct GaState {
  int generation = 0;  // generations completed after the initial population
  long evaluations = 0;
  int stalled = 0;
  std::mt19937_64 rng;
  std::vector<Individual> population;  // evaluated, the champion first
  std::vector<GenerationRecord> history;
};

// The initial population: the given seeds (e.g. the default gains) first, then uniform random
// genes; evaluated.
GaState ga_start(const GainProblem& problem, const GaSettings& settings, std::uint64_t seed,
                 const std::vector<Genes>& seeds, int threads);
bool ga_finished(const GaState& state, const GaSettings& settings);
// One generation: selection, crossover, mutation, evaluation of the children, elitism.
void ga_generation(const GainProblem& problem, const GaSettings& settings, GaState& state, int threads);

Json ga_state_json(const GaState& state);
// The state as written by ga_state_json(): every key there, of its type, every number finite.
GaState ga_state_from_json(const Json& json, const std::string& where);

// Checkpoints: {"format": kCheckpointFormat, "config": the run's config, "state": the GA state}.
inline constexpr const char* kCheckpointFormat = "jointly-ga-checkpoint-1";
constexpr long long kMaxEpisodes = 1000000000;  // per evaluation, in a checkpoint
Json ga_checkpoint_json(const GaState& state, const Json& config);
// A checkpoint validated in full before a run resumes from it: the format tag; the same `config`;
// a state this run could have reached under `settings` (generation at most settings.generations,
// the evaluation count of that generation, settings.population individuals sorted by fitness,
// each with problem.dimension() genes within the problem's bounds, one history record per
// generation). Anything else is an InputError naming `where` and the key.
GaState read_ga_checkpoint(const Json& checkpoint, const std::string& where, const Json& config,
                           const GaSettings& settings, const GainProblem& problem);

}  // namespace jointly
