// The chatter bounds of a run (fitness.hpp, ChatterBounds) steer the GA: on targets where the
// default gains turn their joints beyond issue 6's bounds, the time fitness alone keeps gains that
// chatter, and the same run under the bounds ends with a champion within them on every episode.
#include "support/hrp2_gain_problem.hpp"

#include <jointly/evolve/ga.hpp>

#include <gtest/gtest.h>

namespace jointly {
namespace {

const ChatterBounds kIssueBounds{0.5, 3};

// Three targets of hrp2_train.json whose default-gain episodes are beyond the bounds (0.95 / 3.2,
// 1.10 / 5.5 and 0.91 / 4.5 reversals per second, mean / worst joint).
Scenario rough_targets() {
  return testing::few_targets("rough", {{0.3, -0.3, 0.8}, {0.45, -0.2, 0.7}, {0.15, -0.45, 1.0}});
}

// The time champion of a small fixed-seed GA, its episodes' results.
std::vector<EpisodeResult> time_champion_episodes(const ChatterBounds& bounds) {
  const Robot robot = load_robot("hrp2");
  const GainProblem problem(Evaluator(robot, rough_targets(), FitnessKind::time, bounds));
  GaSettings settings;
  settings.population = 12;
  settings.generations = 8;
  Ga ga(problem, settings, 3, {problem.genes(robot.default_gains)});
  ga.start(2);
  while (!ga.finished()) ga.step(2);
  const Gains champion = problem.gains(ga.champion().genes);
  std::vector<EpisodeResult> results;
  for (const EpisodeSpec& e : problem.evaluator().episodes()) results.push_back(problem.evaluator().run(champion, e));
  return results;
}

// Measured: without the bounds the champion's three episodes read 0.95 / 3.2, 1.08 / 8.1 and
// 0.94 / 4.7 (0.32-0.43 s); with them 0.15 / 2.3, 0.35 / 1.5 and 0.38 / 2.9 (0.44-0.70 s).
TEST(ChatterBounds, TheGaFindsGainsWithinThemWhereTheTimeFitnessAloneKeepsChatter) {
  int beyond_unbounded = 0;
  for (const EpisodeResult& r : time_champion_episodes({})) {
    EXPECT_EQ(r.outcome, Outcome::reached);
    beyond_unbounded += kIssueBounds.excess(r.metrics) > 0;
  }
  EXPECT_GE(beyond_unbounded, 1);
  for (const EpisodeResult& r : time_champion_episodes(kIssueBounds)) {
    EXPECT_EQ(r.outcome, Outcome::reached);
    EXPECT_LE(r.metrics.chatter, kIssueBounds.mean);
    EXPECT_LE(r.metrics.chatter_worst_joint, kIssueBounds.worst_joint);
  }
}

}  // namespace
}  // namespace jointly
