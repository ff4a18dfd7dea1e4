// The island model's rules, apart from how islands talk (island_network.hpp) and from what each
// island runs (any optimiser with a population): every island evolves its own population, and
// every `every` generations sends copies of its `count` best to its destinations and replaces its
// worst with the best of what it receives.
#pragma once

#include <jointly/evolve/ga.hpp>
#include <jointly/evolve/island_network.hpp>
#include <jointly/evolve/problem.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace jointly {

struct MigrationSettings {
  int every = 5;  // generations between migrations
  int count = 2;  // individuals sent by each island to each destination, and taken in
  Topology topology = Topology::ring;
};

// Island k's seed: the run's seed itself for island 0 (so one island is the plain run), else a
// SplitMix64 mix of both, so that no two islands draw the same stream.
std::uint64_t island_seed(std::uint64_t run_seed, int island);

// Whether a migration follows generation `generation` (counted from 1 after the first population).
bool migrates_after(const MigrationSettings& m, int generation);

// Copies of the `count` best of a population sorted champion first.
std::vector<Individual> emigrants(const std::vector<Individual>& sorted, int count);

// The best `count` of `arrivals` (ties to the earlier one: arrivals come in source rank order)
// replace the worst of `sorted`, which stays sorted champion first (ties keep residents ahead of
// newcomers). Returns how many were taken in.
int take_migrants(std::vector<Individual>& sorted, std::vector<Individual> arrivals, int count);

// Migrants counted after a generation: how many this island took in and how many it sent.
struct MigrationRecord {
  int generation = 0;
  int in = 0;
  int out = 0;
};

inline constexpr const char* kIslandCheckpointFormat = "jointly-island-checkpoint-1";

// One island of an island-model run (pagmo's island, on MPI): a GA that, after every generation
// the migration settings name, sends copies of its best to its destinations over `network` and
// takes the best of what its sources sent in place of its worst. Migration happens at generation
// barriers, in rank order, so the run depends on the seed and the number of islands only, never
// on message timing or threads. Every island of a run must step in lockstep (the exchange is a
// collective); its GA's seed should be island_seed(run seed, rank).
class Island final : public Optimizer {
 public:
  Island(Ga ga, const IslandNetwork& network, MigrationSettings migration);

  std::string name() const override { return ga_.name() + " island " + std::to_string(network_.rank()); }
  void start(int threads) override;
  bool finished() const override { return ga_.finished(); }
  // The migration that follows the last generation, if the settings name it, then a generation:
  // between two steps the population is the one the last history row recorded.
  void step(int threads) override;
  const Problem& problem() const override { return ga_.problem(); }
  const Individual& champion() const override { return ga_.champion(); }
  const std::vector<GenerationRecord>& history() const override { return ga_.history(); }
  long budget() const override { return ga_.budget(); }
  const std::vector<MigrationRecord>& migrations() const { return migrations_; }

  bool pausable() const override { return true; }
  std::string format() const override { return kIslandCheckpointFormat; }
  // The GA's state with the island's place in the run and its migrations; restore() refuses a
  // state written by another island or under another number of islands, or whose migrations are
  // not the ones made before its generation.
  Json state_json() const override;
  void restore(const Json& state, const std::string& where) override;

 private:
  void migrate();

  Ga ga_;
  const IslandNetwork& network_;
  MigrationSettings migration_;
  std::vector<MigrationRecord> migrations_;
};

// What rank 0 learns of every island at the end of a run (IslandNetwork::gather).
struct IslandReport {
  Individual champion;
  std::vector<GenerationRecord> history;
  std::vector<MigrationRecord> migrations;
};

// Rank 0 gets every island's report, in rank order; the others an empty list. A collective.
std::vector<IslandReport> gather_reports(const IslandNetwork& network, const Optimizer& optimizer,
                                         const std::vector<MigrationRecord>& migrations);

// The island whose champion is best (ties to the lower rank).
std::size_t best_island(const std::vector<IslandReport>& reports);

}  // namespace jointly
