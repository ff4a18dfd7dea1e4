// Every optimiser behind the one interface (optimizer.hpp) on analytic functions, where the
// answer is known: the budget is kept (evaluations counted in the problem itself), the champion
// never gets worse and is what its genes give, it gets near the known minimum, and 1 and 2
// threads give the same bits. On a problem whose minimum moves with the generation, the GA scores
// its elites again on each generation's function.
#include <jointly/evolve/ga.hpp>
#include <jointly/evolve/nlopt_optimizer.hpp>
#include <jointly/evolve/pagmo_optimizer.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace jointly {
namespace {

// An analytic user problem: f on [lower, upper]^dimension, counting its evaluations (copies
// share the count, as the optimiser owns a copy).
struct Analytic {
  std::size_t n;
  double low, high;
  std::function<double(const Genes&)> f;
  std::shared_ptr<std::atomic<long>> calls = std::make_shared<std::atomic<long>>(0);

  std::size_t dimension() const { return n; }
  double lower() const { return low; }
  double upper() const { return high; }
  Evaluation evaluate(const Genes& x) const {
    ++*calls;
    Evaluation e;
    e.fitness = f(x);
    return e;
  }
};

double sphere(const Genes& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return s;
}

double rosenbrock(const Genes& x) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}

Analytic sphere_problem() { return {5, -5, 5, sphere}; }
Analytic rosenbrock_problem() { return {4, -2, 2, rosenbrock}; }

GaSettings ga_settings() {
  GaSettings s;
  s.population = 20;
  s.generations = 40;
  return s;
}

// The optimisers under test, by name, on a problem; all start from the same point.
std::unique_ptr<Optimizer> make(const std::string& name, const Analytic& problem) {
  const Genes start(problem.n, 0.6 * problem.low);
  NloptSettings nlopt;
  nlopt.evaluations = 20 + 40 * 18;  // the GA's budget
  if (name == "ga") return std::make_unique<Ga>(problem, ga_settings(), 11, std::vector<Genes>{start});
  if (name == "ga+bobyqa")
    return std::make_unique<Polished>(std::make_unique<Ga>(problem, ga_settings(), 11, std::vector<Genes>{start}), "bobyqa", 200);
  if (name == "esch+sbplx")
    return std::make_unique<Polished>(std::make_unique<NloptOptimizer>(problem, NloptSettings{"esch", nlopt.evaluations, 0}, 11, start, 20),
                                      "sbplx", 200);
  if (name.starts_with("pagmo-")) return std::make_unique<PagmoOptimizer>(problem, PagmoSettings{name.substr(6), 20, nlopt.evaluations}, 11, start);
  nlopt.algorithm = name;
  return std::make_unique<NloptOptimizer>(problem, nlopt, 11, start, 20);
}

struct Finished {
  std::unique_ptr<Optimizer> optimizer;
  long calls;
};

Finished run(const std::string& name, const Analytic& problem, int threads) {
  *problem.calls = 0;
  Finished r{make(name, problem), 0};
  r.optimizer->start(threads);
  while (!r.optimizer->finished()) r.optimizer->step(threads);
  r.calls = *problem.calls;
  return r;
}

struct Case {
  std::string optimizer;
  std::string function;
  double reaches;  // the champion's fitness at most this (the minimum is 0)
};

class OnAnalytic : public ::testing::TestWithParam<Case> {
 protected:
  Analytic problem() const { return GetParam().function == "sphere" ? sphere_problem() : rosenbrock_problem(); }
};

TEST_P(OnAnalytic, KeepsTheBudgetNeverGetsWorseAndGetsNearTheMinimum) {
  const Analytic p = problem();
  const Finished r = run(GetParam().optimizer, p, 2);
  const Optimizer& o = *r.optimizer;
  EXPECT_EQ(r.calls, o.evaluations());
  EXPECT_LE(r.calls, o.budget());
  EXPECT_GT(r.calls, o.budget() / 2);  // it used its budget rather than stopping at once
  const std::vector<GenerationRecord>& h = o.history();
  ASSERT_FALSE(h.empty());
  for (std::size_t g = 1; g < h.size(); ++g) {
    EXPECT_LE(h[g].best, h[g - 1].best) << "record " << g;
    EXPECT_GE(h[g].evaluations, h[g - 1].evaluations) << "record " << g;
  }
  EXPECT_EQ(h.back().best, o.champion().evaluation.fitness);
  EXPECT_EQ(p.f(o.champion().genes), o.champion().evaluation.fitness);
  for (double g : o.champion().genes) {
    EXPECT_GE(g, p.low);
    EXPECT_LE(g, p.high);
  }
  // The start point (every gene at 0.6 x the lower bound; -1.2 on Rosenbrock, its classic start) is in every first population.
  EXPECT_LE(h.front().best, p.f(Genes(p.n, 0.6 * p.low)));
  EXPECT_LE(o.champion().evaluation.fitness, GetParam().reaches);
}

TEST_P(OnAnalytic, OneAndTwoThreadsGiveTheSameBits) {
  const Analytic p = problem();
  const Finished one = run(GetParam().optimizer, p, 1), two = run(GetParam().optimizer, p, 2);
  EXPECT_EQ(one.optimizer->champion().genes, two.optimizer->champion().genes);
  ASSERT_EQ(one.optimizer->history().size(), two.optimizer->history().size());
  for (std::size_t g = 0; g < one.optimizer->history().size(); ++g)
    EXPECT_EQ(one.optimizer->history()[g].best, two.optimizer->history()[g].best) << "record " << g;
}

// Thresholds: the minima are 0, the start point scores 45 (sphere) and 2105 (Rosenbrock); each
// threshold is about 3 to 5 times what the run reached when it was written (GA 0.0018 and 3.7,
// GA + BOBYQA 5e-142 and 0.024, ESCH 0.17, CRS2 0.038, ISRES 2.8, ESCH + Sbplx 1.3e-8; pagmo's,
// population 20: SGA 0.91, DE 0.25 and 1.5, SaDE 0.0096, PSO 0.99, PSO-gen 1.5, CMA-ES 2.1e-4 and
// 0.35, xNES 0.14). The polished runs must end far closer than the global runs alone.
INSTANTIATE_TEST_SUITE_P(Optimizers, OnAnalytic,
                         ::testing::Values(Case{"ga", "sphere", 0.01}, Case{"ga", "rosenbrock", 15.0},
                                           Case{"ga+bobyqa", "sphere", 1e-6}, Case{"ga+bobyqa", "rosenbrock", 0.1},
                                           Case{"esch", "sphere", 0.6}, Case{"crs2", "sphere", 0.15},
                                           Case{"isres", "sphere", 10.0}, Case{"esch+sbplx", "sphere", 1e-6},
                                           Case{"pagmo-sga", "sphere", 4.0}, Case{"pagmo-de", "sphere", 1.0},
                                           Case{"pagmo-sade", "sphere", 0.05}, Case{"pagmo-pso", "sphere", 4.0},
                                           Case{"pagmo-pso_gen", "sphere", 6.0}, Case{"pagmo-cmaes", "sphere", 1e-3},
                                           Case{"pagmo-xnes", "sphere", 0.6}, Case{"pagmo-cmaes", "rosenbrock", 1.5},
                                           Case{"pagmo-de", "rosenbrock", 6.0}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.optimizer + "_" + info.param.function;
                           for (char& c : name)
                             if (c == '+' || c == '-') c = '_';
                           return name;
                         });

// f_g(x) = |x - c_g|^2 with a centre that moves every generation: a stand-in for episodes drawn
// anew per generation.
struct Moving {
  long generation = 0;
  std::size_t dimension() const { return 3; }
  double lower() const { return -4; }
  double upper() const { return 4; }
  Genes centre() const { return Genes(3, std::sin(static_cast<double>(generation))); }
  double f(const Genes& x) const {
    double s = 0;
    const Genes c = centre();
    for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - c[i]) * (x[i] - c[i]);
    return s;
  }
  Evaluation evaluate(const Genes& x) const {
    Evaluation e;
    e.fitness = f(x);
    return e;
  }
  bool resamples() const { return true; }
  void draw(long g) { generation = g; }
};

TEST(GaResampling, ScoresEveryIndividualAndTheElitesOnTheGenerationsFunction) {
  GaSettings s;
  s.population = 10;
  s.generations = 6;
  s.elites = 3;
  Ga ga(Moving{}, s, 5);
  ga.start(2);
  while (!ga.finished()) {
    ga.step(2);
    const Moving& m = *ga.problem().extract<Moving>();
    EXPECT_EQ(m.generation, ga.state().generation);
    for (const Individual& i : ga.state().population) EXPECT_EQ(i.evaluation.fitness, m.f(i.genes));
  }
  // Elites are evaluated again: the whole population each generation.
  EXPECT_EQ(ga.evaluations(), 10 + 6 * 10);
  EXPECT_EQ(ga.budget(), ga.evaluations());
}

}  // namespace
}  // namespace jointly
