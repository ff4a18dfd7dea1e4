// The island model's rules, apart from how islands talk (island_network.hpp) and from what each
// island runs (any optimiser with a population): every island evolves its own population, and
// every `every` generations sends copies of its `count` best to its destinations and replaces its
// worst with the best of what it receives.
#pragma once

#include <jointly/evolve/island_network.hpp>
#include <jointly/evolve/problem.hpp>

#include <cstdint>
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

}  // namespace jointly
