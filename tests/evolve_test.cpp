// The GA on a small fixed-seed HRP-2 problem: elitism, convergence, determinism across thread
// counts, and an exact round trip of its state through a checkpoint.
#include "support/hrp2_gain_problem.hpp"

#include <jointly/evolve/ga.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

// The GA settings these tests start from, on the floor and chest-height targets.
struct SmallProblem : testing::Hrp2GainProblem {
  SmallProblem()
      : Hrp2GainProblem(testing::few_targets("test", {{0.25, -0.15, 0.05}, {0.3, -0.3, 0.8}}), FitnessKind::energy) {
    settings.population = 8;
    settings.generations = 5;
  }
  GaSettings settings;
};

const SmallProblem& small() {
  static const SmallProblem p;
  return p;
}

GaState run_ga(int threads, int generations) {
  const SmallProblem& p = small();
  GaSettings settings = p.settings;
  settings.generations = generations;
  GaState s = ga_start(p.problem, settings, 7, {p.default_genes}, threads);
  while (!ga_finished(s, settings)) ga_generation(p.problem, settings, s, threads);
  return s;
}

TEST(Ga, ChampionNeverGetsWorseAndBeatsTheDefaultGains) {
  const SmallProblem& p = small();
  const GaState s = run_ga(2, 5);
  ASSERT_EQ(s.history.size(), 6u);
  for (std::size_t g = 1; g < s.history.size(); ++g) EXPECT_LE(s.history[g].best, s.history[g - 1].best) << "generation " << g;
  // The default gains are in the first population, so the first champion is at least as good.
  const double defaults = p.problem.evaluate(p.problem.genes(p.robot.default_gains)).fitness;
  EXPECT_LE(s.history.front().best, defaults);
  EXPECT_EQ(s.population.front().evaluation.reached, 2);
  // Measured (with the target share min(1, D1/D2)): the default gains cost 263 J per episode, this
  // run's champion 241 J after five generations. The threshold (250 J) leaves room for another
  // libm, not for a broken GA.
  EXPECT_GT(defaults, 255.0);
  EXPECT_LT(s.population.front().evaluation.fitness, 250.0);
  // The champion's recorded fitness is what its genes give.
  EXPECT_EQ(p.problem.evaluate(s.population.front().genes).fitness, s.population.front().evaluation.fitness);
}

TEST(Ga, SameSeedSameResultForAnyThreadCount) {
  const GaState one = run_ga(1, 3), two = run_ga(2, 3);
  ASSERT_EQ(one.population.size(), two.population.size());
  for (std::size_t k = 0; k < one.population.size(); ++k) {
    EXPECT_EQ(one.population[k].genes, two.population[k].genes);
    EXPECT_EQ(one.population[k].evaluation.fitness, two.population[k].evaluation.fitness);
  }
}

TEST(Ga, CheckpointStateRoundTripsExactly) {
  const SmallProblem& p = small();
  GaState s = run_ga(2, 2);
  GaState copy = ga_state_from_json(Json::parse(ga_state_json(s).dump()), "test");
  EXPECT_EQ(ga_state_json(copy), ga_state_json(s));
  // Both continue identically: the generator's state came through.
  ga_generation(p.problem, p.settings, s, 2);
  ga_generation(p.problem, p.settings, copy, 1);
  EXPECT_EQ(ga_state_json(copy), ga_state_json(s));
}

TEST(Ga, StopsOnEvaluationsAndOnStall) {
  const SmallProblem& p = small();
  GaSettings budget = p.settings;
  budget.generations = 100;
  budget.max_evaluations = 20;  // 8 first, then 6 children a generation: done after two
  GaState s = ga_start(p.problem, budget, 7, {}, 2);
  while (!ga_finished(s, budget)) ga_generation(p.problem, budget, s, 2);
  EXPECT_EQ(s.generation, 2);
  EXPECT_EQ(s.evaluations, 20);

  GaSettings stall = p.settings;
  stall.generations = 100;
  stall.stall_generations = 2;
  GaState t = ga_start(p.problem, stall, 7, {}, 2);
  while (!ga_finished(t, stall)) ga_generation(p.problem, stall, t, 2);
  ASSERT_GE(t.history.size(), 3u);
  const std::size_t n = t.history.size();
  EXPECT_EQ(t.stalled, 2);
  EXPECT_EQ(t.history[n - 1].best, t.history[n - 3].best);  // two generations without a better champion
  EXPECT_LT(t.generation, 100);
}

TEST(Ga, GenesAndGainsConvertBothWays) {
  const SmallProblem& p = small();
  const Genes genes = p.problem.genes(p.robot.default_gains);
  ASSERT_EQ(genes.size(), 2u * p.robot.model.size());
  const Gains back = p.problem.gains(genes);
  for (int i = 0; i < p.robot.model.size(); ++i) {
    EXPECT_NEAR(back.alpha_target[i], p.robot.default_gains.alpha_target[i], 1e-15);
    EXPECT_NEAR(back.alpha_com[i], p.robot.default_gains.alpha_com[i], 1e-15);
  }
}

}  // namespace
}  // namespace jointly
