// Islands of a GA on two MPI ranks: what migrates, determinism, resume, and what migration buys.
#include "island_test_support.hpp"
#include "../support/hrp2_robot.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/gain_problem.hpp>
#include <jointly/evolve/islands.hpp>
#include <jointly/robots/robot.hpp>
#include <jointly/runs/run_config.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace jointly::test {
namespace {

struct Sphere {
  std::size_t dimension() const { return 4; }
  double lower() const { return -5; }
  double upper() const { return 5; }
  Evaluation evaluate(const Genes& x) const {
    Evaluation e;
    for (double v : x) e.fitness += v * v;
    return e;
  }
};

Island sphere_island(int generations, MigrationSettings migration) {
  GaSettings s;
  s.population = 10;
  s.generations = generations;
  return Island(Ga(Sphere{}, s, island_seed(7, network().rank())), network(), migration);
}

Island run_to_end(Island island, int threads) {
  island.start(threads);
  while (!island.finished()) island.step(threads);
  return island;
}

// The state of island `rank - 1` (on a ring of two: the other one), on every island.
Json previous_islands_state(const Island& island) {
  return Json::parse(network().exchange(island.state_json().dump(), Topology::ring).at(0));
}

std::vector<Individual> population_of(const Json& state) {
  std::vector<Individual> population;
  for (const Json& i : state.at("ga").at("population")) population.push_back(individual_from_json(i, "population"));
  return population;
}

TEST(Island, MigrantsAreTheSendersBestAndReplaceTheReceiversWorst) {
  // Every individual an elite: a generation replaces nobody, so the population after the step that
  // migrated is what the migration left, and the sender's between steps is what it sent.
  GaSettings s;
  s.population = 10;
  s.elites = 10;
  s.generations = 3;
  Island island(Ga(Sphere{}, s, island_seed(7, network().rank())), network(), {1, 1, Topology::ring});
  island.start(1);
  island.step(1);
  EXPECT_TRUE(island.migrations().empty()) << "the migration after generation 1 is the next step's";
  const Json sender = previous_islands_state(island);
  island.step(1);  // one migrant each way, then generation 2
  ASSERT_EQ(island.migrations().size(), 1u);
  EXPECT_EQ(island.migrations()[0].generation, 1);
  EXPECT_EQ(island.migrations()[0].in, 1);
  EXPECT_EQ(island.migrations()[0].out, 1);
  // The sender's best of generation 1 is now in this island's population: islands of different
  // seeds share no genes otherwise.
  const std::vector<Individual> theirs = population_of(sender);
  EXPECT_EQ(theirs.front().evaluation.fitness, sender.at("ga").at("history").back().at("best").get<double>());
  const std::vector<Individual> mine = population_of(island.state_json());
  EXPECT_TRUE(std::any_of(mine.begin(), mine.end(), [&](const Individual& i) { return i.genes == theirs.front().genes; }));
  EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end(), [](const Individual& a, const Individual& b) {
    return a.evaluation.fitness < b.evaluation.fitness;
  }));
}

TEST(Island, TheSameRunGivesTheSameBitsOnOneAndTwoThreads) {
  const MigrationSettings full{2, 2, Topology::full};
  EXPECT_EQ(run_to_end(sphere_island(8, full), 1).state_json().dump(), run_to_end(sphere_island(8, full), 2).state_json().dump());
}

// Paused after every step, at and between migrations, with migration after every generation and
// after every second one.
TEST(Island, AResumedIslandEndsWhereAnUninterruptedOneDoes) {
  for (int every : {1, 2}) {
    const MigrationSettings migration{every, 2, Topology::ring};
    const std::string uninterrupted = run_to_end(sphere_island(8, migration), 1).state_json().dump();
    for (int pause = 1; pause < 8; ++pause) {
      Island first = sphere_island(8, migration);
      first.start(1);
      for (int g = 0; g < pause; ++g) first.step(1);
      Island resumed = sphere_island(8, migration);
      resumed.restore(Json::parse(first.state_json().dump()), "checkpoint");
      while (!resumed.finished()) resumed.step(1);
      EXPECT_EQ(resumed.state_json().dump(), uninterrupted) << "migration every " << every << ", paused after " << pause;
    }
  }
}

TEST(Island, RefusesTheCheckpointOfAnotherIslandOrIslandCount) {
  Island island = sphere_island(4, {2, 2, Topology::ring});
  island.start(1);
  Json other_count = island.state_json();
  other_count["islands"] = 3;
  try {
    sphere_island(4, {2, 2, Topology::ring}).restore(other_count, "c.json");
    ADD_FAILURE() << "a checkpoint of 3 islands was accepted on 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mpirun -n 3"), std::string::npos) << e.what();
  }
  Json other_island = island.state_json();
  other_island["island"] = 1 - network().rank();
  EXPECT_THROW(sphere_island(4, {2, 2, Topology::ring}).restore(other_island, "c.json"), InputError);
}

TEST(Island, RefusesACheckpointWhoseMigrationsAreNotTheOnesBeforeItsGeneration) {
  const MigrationSettings migration{2, 2, Topology::ring};
  Island island = sphere_island(6, migration);
  island.start(1);
  for (int g = 0; g < 4; ++g) island.step(1);  // at generation 4: the migration after 2 made, the one after 4 not yet
  const Json state = island.state_json();
  EXPECT_NO_THROW(sphere_island(6, migration).restore(state, "c.json"));
  Json made_early = state;
  made_early["migrations"].push_back({4, 2, 2});
  Json one_missing = state;
  one_missing["migrations"] = Json::array();
  for (const Json& bad : {made_early, one_missing}) {
    try {
      sphere_island(6, migration).restore(bad, "c.json");
      ADD_FAILURE() << "accepted migrations " << bad["migrations"].dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("c.json: migrations: expected migrations after generations [2]"), std::string::npos)
          << e.what();
    }
  }
}

// The smoke preset on 2 islands from `seed`: the best champion over both islands, on rank 0 (which
// gathers them), with migration every `every` generations or never.
double best_of_islands(int every, int seed) {
  RunConfig c = read_run_config(std::string(JOINTLY_CONFIGS) + "/smoke.json");
  c.seed = seed;
  c.migration = {every, 2, Topology::ring};
  const Robot robot = testing::hrp2_robot(false);  // the paper's support leg, under which the figures below were measured
  GainProblem problem(Evaluator(robot, c.scenario, c.fitness), c.gene_min, c.gene_max);
  const Genes start = problem.genes(robot.default_gains);
  std::unique_ptr<Island> island = make_island(c, std::move(problem), start, network());
  island->start(1);
  while (!island->finished()) island->step(1);
  const std::vector<IslandReport> reports = gather_reports(network(), *island, island->migrations());
  return reports.empty() ? 0 : reports[best_island(reports)].champion.evaluation.fitness;
}

// On one seed a migrant may as well pull an island out of a better basin, so the claim is over
// seeds 1 to 10: migration wins on more seeds than it loses, and its best summed over them is
// lower. Measured on this build: better on 4 seeds (by 0.7-7 %), the same on 5, worse on 1 (by
// 7 %); 965.0 J summed against 970.2 J (the table in docs/evolution.md).
TEST(Island, MigrationBeatsIsolationOnTheSmokePresetOverSeeds) {
  int wins = 0, losses = 0;
  double with_migration = 0, isolated = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    const double migrating = best_of_islands(2, seed), alone = best_of_islands(0, seed);
    wins += migrating < alone;
    losses += migrating > alone;
    with_migration += migrating;
    isolated += alone;
  }
  if (network().rank() == 0) {
    EXPECT_GT(wins, losses);
    EXPECT_LT(with_migration, isolated) << with_migration << " J against " << isolated << " J";
  }
}

}  // namespace
}  // namespace jointly::test
