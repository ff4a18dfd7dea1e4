// The GA on a small fixed-seed HRP-2 problem: elitism, convergence, determinism across thread
// counts, an exact round trip of its state through a checkpoint, and pause / resume without the
// CLI.
#include "support/hrp2_gain_problem.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/checkpoint.hpp>
#include <jointly/evolve/ga.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

// The GA settings these tests start from, on the floor and chest-height targets.
struct SmallProblem : testing::Hrp2GainProblem {
  SmallProblem()
      // The paper's support leg: with the profile's waiting one the default gains already spend
      // 105 J here, against 130 J, and five generations of eight find no 10 % below that.
      : Hrp2GainProblem(testing::few_targets("test", {{0.25, -0.15, 0.05}, {0.3, -0.3, 0.8}}), FitnessKind::energy, false) {
    settings.population = 8;
    settings.generations = 5;
  }
  GaSettings settings;
};

const SmallProblem& small() {
  static const SmallProblem p;
  return p;
}

Ga small_ga(int generations, std::vector<Genes> seeds = {small().default_genes}) {
  GaSettings settings = small().settings;
  settings.generations = generations;
  return Ga(small().problem, settings, 7, std::move(seeds));
}

void run_to_end(Optimizer& optimizer, int threads) {
  while (!optimizer.finished()) optimizer.step(threads);
}

Ga run_ga(int threads, int generations) {
  Ga ga = small_ga(generations);
  ga.start(threads);
  run_to_end(ga, threads);
  return ga;
}

TEST(Ga, ChampionNeverGetsWorseAndBeatsTheDefaultGains) {
  const SmallProblem& p = small();
  const Ga ga = run_ga(2, 5);
  const GaState& s = ga.state();
  ASSERT_EQ(s.history.size(), 6u);
  for (std::size_t g = 1; g < s.history.size(); ++g) EXPECT_LE(s.history[g].best, s.history[g - 1].best) << "generation " << g;
  // The default gains are in the first population, so the first champion is at least as good.
  const double defaults = p.problem.evaluate(p.problem.genes(p.robot.default_gains)).fitness;
  EXPECT_LE(s.history.front().best, defaults);
  EXPECT_EQ(s.population.front().evaluation.reached, 2);
  // Measured (since the agents' acceleration limit): the default gains cost 129.9 J per episode.
  // The thresholds leave room for another libm, not for a broken GA.
  EXPECT_GT(defaults, 120.0);
  EXPECT_LT(ga.champion().evaluation.fitness, 0.9 * defaults) << "champion " << ga.champion().evaluation.fitness;
  // The champion's recorded fitness is what its genes give.
  EXPECT_EQ(p.problem.evaluate(ga.champion().genes).fitness, ga.champion().evaluation.fitness);
}

TEST(Ga, SameSeedSameResultForAnyThreadCount) {
  const Ga one = run_ga(1, 3), two = run_ga(2, 3);
  EXPECT_EQ(one.state_json(), two.state_json());
}

TEST(Ga, CheckpointStateRoundTripsExactly) {
  Ga ga = run_ga(2, 2);
  Ga copy = small_ga(5);
  copy.restore(Json::parse(ga.state_json().dump()), "test");
  EXPECT_EQ(copy.state_json(), ga.state_json());
  // Both continue identically: the generator's state came through.
  Ga longer = small_ga(5);
  longer.restore(ga.state_json(), "test");
  longer.step(2);
  copy.step(1);
  EXPECT_EQ(copy.state_json(), longer.state_json());
}

// What `jointly evolve --pause-after 2`, then `--resume` does, without the CLI: a checkpoint
// after two generations, a new optimiser restored from it, run to the end.
TEST(Ga, PausedAndResumedEndsWhereAnUninterruptedRunDoes) {
  const Json config = {{"test", "pause"}};
  const Ga whole = run_ga(2, 4);
  Ga first = small_ga(4);
  first.start(2);
  first.step(2);
  first.step(2);
  const Json checkpoint = Json::parse(checkpoint_json(first, config).dump());
  EXPECT_EQ(checkpoint["format"], kGaCheckpointFormat);
  Ga second = small_ga(4);
  restore_checkpoint(second, checkpoint, "checkpoint.json", config);
  run_to_end(second, 1);
  EXPECT_EQ(second.state_json(), whole.state_json());
  // Another config, or a state this run could not have reached, is refused naming the key.
  EXPECT_THROW(restore_checkpoint(second, checkpoint, "checkpoint.json", {{"test", "other"}}), InputError);
  Json beyond = checkpoint;
  beyond["state"]["evaluations"] = 99;
  try {
    restore_checkpoint(second, beyond, "checkpoint.json", config);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.json: state.evaluations"), std::string::npos) << e.what();
  }
}

TEST(Ga, StopsOnEvaluationsAndOnStall) {
  const SmallProblem& p = small();
  GaSettings budget = p.settings;
  budget.generations = 100;
  budget.max_evaluations = 20;  // 8 first, then 6 children a generation: done after two
  Ga a(p.problem, budget, 7);
  a.start(2);
  run_to_end(a, 2);
  EXPECT_EQ(a.state().generation, 2);
  EXPECT_EQ(a.evaluations(), 20);
  EXPECT_EQ(a.budget(), 20);

  GaSettings stall = p.settings;
  stall.generations = 100;
  stall.stall_generations = 2;
  Ga t(p.problem, stall, 7);
  t.start(2);
  run_to_end(t, 2);
  const std::vector<GenerationRecord>& h = t.history();
  ASSERT_GE(h.size(), 3u);
  const std::size_t n = h.size();
  EXPECT_EQ(t.state().stalled, 2);
  EXPECT_EQ(h[n - 1].best, h[n - 3].best);  // two generations without a better champion
  EXPECT_LT(t.state().generation, 100);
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
