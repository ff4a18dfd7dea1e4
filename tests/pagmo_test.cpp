// pagmo2's algorithms behind our Optimizer (evolve/pagmo_optimizer.hpp), beyond what
// optimizer_test.cpp checks of every optimiser: the hard budget part way through a generation,
// refused settings, the hypervolume against a hand-computed case, and NSGA-II's front checked
// against every candidate the run evaluated.
#include <jointly/core/error.hpp>
#include <jointly/evolve/pagmo_optimizer.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

namespace jointly {
namespace {

std::size_t index_of(FitnessKind kind) {
  return static_cast<std::size_t>(std::find(kFitnessKinds.begin(), kFitnessKinds.end(), kind) - kFitnessKinds.begin());
}

// Schaffer's two objectives in 3 dimensions: f1 = |x|^2 (as "time"), f2 = |x - 2|^2 (as "energy"),
// whose Pareto set is the segment from 0 to (2, 2, 2). The fitness is f1. Every evaluation is
// logged (copies share the log; the batch runs on several threads).
struct TwoObjectives {
  struct Log {
    std::mutex mutex;
    std::vector<std::pair<Genes, std::vector<double>>> evaluated;
  };
  std::shared_ptr<Log> log = std::make_shared<Log>();

  static double f1(const Genes& x) {
    double s = 0;
    for (double v : x) s += v * v;
    return s;
  }
  static double f2(const Genes& x) {
    double s = 0;
    for (double v : x) s += (v - 2) * (v - 2);
    return s;
  }
  std::size_t dimension() const { return 3; }
  double lower() const { return -4; }
  double upper() const { return 4; }
  Evaluation evaluate(const Genes& x) const {
    Evaluation e;
    e.fitness = f1(x);
    e.fitness_by_kind[index_of(FitnessKind::time)] = f1(x);
    e.fitness_by_kind[index_of(FitnessKind::energy)] = f2(x);
    const std::lock_guard lock(log->mutex);
    log->evaluated.push_back({x, {f1(x), f2(x)}});
    return e;
  }
};

struct Sphere {
  std::shared_ptr<long> calls = std::make_shared<long>(0);
  std::size_t dimension() const { return 4; }
  double lower() const { return -5; }
  double upper() const { return 5; }
  Evaluation evaluate(const Genes& x) const {
    ++*calls;  // evaluate_each on one thread: one task
    Evaluation e;
    for (double v : x) e.fitness += v * v;
    return e;
  }
  void evaluate_all(std::vector<Individual>& individuals, int /*threads*/) const {
    for (Individual& i : individuals) i.evaluation = evaluate(i.genes);
  }
};

PagmoOptimizer front_run(const TwoObjectives& problem, int threads, long budget = 800) {
  PagmoOptimizer o(problem, PagmoSettings{"nsga2", 20, budget}, 7, Genes(3, 3.5), {FitnessKind::time, FitnessKind::energy});
  o.start(threads);
  while (!o.finished()) o.step(threads);
  return o;
}

TEST(PagmoFront, EveryMemberIsNonDominatedAmongAllEvaluatedAndNoneIsMissing) {
  const TwoObjectives problem;
  const PagmoOptimizer o = front_run(problem, 2);
  const auto& evaluated = problem.log->evaluated;
  ASSERT_EQ(static_cast<long>(evaluated.size()), o.evaluations());
  EXPECT_EQ(o.evaluations(), 800);
  const std::vector<Individual> front = o.front();
  ASSERT_GE(front.size(), 10u);  // NSGA-II spreads along the segment
  for (const Individual& member : front) {
    // Its objectives recomputed here from its genes, not read from the optimiser.
    const std::vector<double> v = {TwoObjectives::f1(member.genes), TwoObjectives::f2(member.genes)};
    EXPECT_EQ(o.objective_values(member.evaluation), v);
    for (const auto& [genes, other] : evaluated) EXPECT_FALSE(other[0] <= v[0] && other[1] <= v[1] && other != v);
  }
  // Completeness: every evaluated candidate that nothing dominates has its objectives in the front.
  for (const auto& entry : evaluated) {
    const std::vector<double>& v = entry.second;  // not a structured binding: clang 14 cannot capture one
    const bool dominated = std::any_of(evaluated.begin(), evaluated.end(), [&](const auto& other) {
      return other.second[0] <= v[0] && other.second[1] <= v[1] && other.second != v;
    });
    if (dominated) continue;
    EXPECT_TRUE(std::any_of(front.begin(), front.end(), [&](const Individual& m) { return o.objective_values(m.evaluation) == v; }));
  }
  for (std::size_t k = 1; k < front.size(); ++k)
    EXPECT_LT(o.objective_values(front[k - 1].evaluation)[0], o.objective_values(front[k].evaluation)[0]);
  // It got near the segment: its extremes are close to f1 = 0 and f2 = 0.
  EXPECT_LT(o.objective_values(front.front().evaluation)[0], 0.5);
  EXPECT_LT(o.objective_values(front.back().evaluation)[1], 0.5);
}

TEST(PagmoFront, OneAndTwoThreadsGiveTheSameFront) {
  const PagmoOptimizer one = front_run(TwoObjectives{}, 1), two = front_run(TwoObjectives{}, 2);
  const std::vector<Individual> a = one.front(), b = two.front();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].genes, b[k].genes) << k;
}

TEST(PagmoFront, TheBudgetStopsPartWayThroughAGeneration) {
  const TwoObjectives problem;
  const PagmoOptimizer o = front_run(problem, 2, 50);  // 20, then 20, then 10 of the third generation
  EXPECT_EQ(o.evaluations(), 50);
  EXPECT_EQ(problem.log->evaluated.size(), 50u);
}

TEST(PagmoSingle, TheBudgetStopsPartWayThroughAGenerationAndTheChampionIsTheBestEvaluated) {
  for (const std::string& algorithm : {std::string("cmaes"), std::string("sga")}) {
    const Sphere problem;
    PagmoOptimizer o(problem, PagmoSettings{algorithm, 10, 55}, 3, Genes(4, 1.0));
    o.start(1);
    EXPECT_LE(o.champion().evaluation.fitness, 4.0) << algorithm;  // the start, (1, 1, 1, 1), is in the first population
    while (!o.finished()) o.step(1);
    EXPECT_EQ(*problem.calls, 55) << algorithm;
    EXPECT_EQ(o.evaluations(), 55) << algorithm;
    double f = 0;
    for (double v : o.champion().genes) f += v * v;
    EXPECT_EQ(f, o.champion().evaluation.fitness) << algorithm;
    EXPECT_LE(f, 4.0) << algorithm;
  }
}

TEST(PagmoInput, RefusedSettingsAreInputErrorsNamingTheKey) {
  auto refused = [](const PagmoSettings& s, std::size_t objectives, const std::string& words) {
    try {
      check_pagmo_settings(s, 3, objectives, "run.json");
      ADD_FAILURE() << "accepted " << s.algorithm;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  refused({"annealing", 20, 100}, 1, "run.json: optimizer.algorithm: unknown pagmo algorithm 'annealing'");
  refused({"nsga2", 20, 100}, 1, "nsga2 needs several objectives");
  refused({"cmaes", 20, 100}, 2, "several objectives need pagmo's nsga2, not 'cmaes'");
  refused({"sade", 5, 100}, 1, "run.json: population: pagmo's sade cannot run with 5 individuals");
  refused({"nsga2", 10, 100}, 2, "run.json: population: pagmo's nsga2 cannot run with 10 individuals");
  refused({"de", 20, 10}, 1, "run.json: population: a budget of 10 evaluations");
  for (const std::string& name : pagmo_algorithms()) EXPECT_NO_THROW(check_pagmo_settings({name, 20, 100}, 3, 1, "run.json")) << name;
}

TEST(Hypervolume, AgainstAHandComputedStaircase) {
  // (1, 3), (2, 2), (3, 1) up to (4, 4): columns of heights 1, 2 and 3, one wide each. (5, 0) does
  // not dominate the reference and adds nothing; (2.5, 2.5) is dominated and adds nothing.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}, {5, 0}, {2.5, 2.5}}, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1}}, {2, 3, 4}), 6.0);
  EXPECT_EQ(hypervolume({{5, 5}}, {4, 4}), 0.0);
  EXPECT_TRUE(dominates({1, 2}, {1, 3}));
  EXPECT_FALSE(dominates({1, 3}, {1, 3}));
  EXPECT_FALSE(dominates({0, 4}, {1, 3}));
}

}  // namespace
}  // namespace jointly
