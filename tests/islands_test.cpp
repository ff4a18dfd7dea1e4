// The island model's rules without MPI (tests/mpi/ runs them across two processes).
#include <jointly/evolve/islands.hpp>

#include <gtest/gtest.h>

#include <set>

namespace jointly {
namespace {

Individual with_fitness(double fitness, double gene) {
  Individual i;
  i.genes = {gene};
  i.evaluation.fitness = fitness;
  return i;
}

std::vector<double> fitnesses(const std::vector<Individual>& population) {
  std::vector<double> f;
  for (const Individual& i : population) f.push_back(i.evaluation.fitness);
  return f;
}

TEST(Islands, RingReceivesFromThePreviousIslandAndSendsToTheNext) {
  EXPECT_EQ(migration_sources(Topology::ring, 0, 4), std::vector<int>{3});
  EXPECT_EQ(migration_destinations(Topology::ring, 0, 4), std::vector<int>{1});
  EXPECT_EQ(migration_sources(Topology::ring, 2, 4), std::vector<int>{1});
  EXPECT_EQ(migration_destinations(Topology::ring, 3, 4), std::vector<int>{0});
  EXPECT_TRUE(migration_sources(Topology::ring, 0, 1).empty());
}

TEST(Islands, FullyConnectedTalksToEveryOtherIslandInRankOrder) {
  EXPECT_EQ(migration_sources(Topology::full, 2, 4), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(migration_destinations(Topology::full, 2, 4), (std::vector<int>{0, 1, 3}));
  EXPECT_TRUE(migration_destinations(Topology::full, 0, 1).empty());
  EXPECT_EQ(topology_named("full"), Topology::full);
  EXPECT_FALSE(topology_named("star").has_value());
}

TEST(Islands, IslandZeroKeepsTheRunSeedAndNoTwoIslandsShareOne) {
  EXPECT_EQ(island_seed(1234, 0), 1234u);
  std::set<std::uint64_t> seeds;
  for (int k = 0; k < 1000; ++k) seeds.insert(island_seed(1234, k));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_NE(island_seed(1234, 1), island_seed(1235, 1));
}

TEST(Islands, MigrationFollowsEveryNthGeneration) {
  const MigrationSettings m{3, 2, Topology::ring};
  EXPECT_FALSE(migrates_after(m, 1));
  EXPECT_TRUE(migrates_after(m, 3));
  EXPECT_TRUE(migrates_after(m, 6));
  EXPECT_FALSE(migrates_after({0, 2, Topology::ring}, 6));  // every 0: never
}

TEST(Islands, EmigrantsAreCopiesOfTheBest) {
  const std::vector<Individual> population = {with_fitness(1, 10), with_fitness(2, 20), with_fitness(3, 30)};
  EXPECT_EQ(fitnesses(emigrants(population, 2)), (std::vector<double>{1, 2}));
  EXPECT_EQ(emigrants(population, 5).size(), 3u);
}

TEST(Islands, TheBestArrivalsReplaceTheWorstResidents) {
  std::vector<Individual> population;
  for (double f : {1, 2, 3, 4, 5}) population.push_back(with_fitness(f, f));
  const int taken = take_migrants(population, {with_fitness(4.5, -1), with_fitness(0.5, -2), with_fitness(9, -3)}, 2);
  EXPECT_EQ(taken, 2);
  EXPECT_EQ(fitnesses(population), (std::vector<double>{0.5, 1, 2, 3, 4.5}));
  EXPECT_EQ(population.front().genes, Genes{-2});  // the migrant's genes came along
}

TEST(Islands, OnEqualFitnessResidentsStayAheadAndEarlierArrivalsWin) {
  std::vector<Individual> population = {with_fitness(1, 1), with_fitness(2, 2), with_fitness(3, 3)};
  take_migrants(population, {with_fitness(2, -1), with_fitness(2, -2)}, 1);
  ASSERT_EQ(fitnesses(population), (std::vector<double>{1, 2, 2}));
  EXPECT_EQ(population[1].genes, Genes{2});   // the resident
  EXPECT_EQ(population[2].genes, Genes{-1});  // the first of the two equal arrivals
}

}  // namespace
}  // namespace jointly
