// What evolving the gains costs, and how our GA does next to pagmo2's optimisers.
//
// The fitness is the HRP-2's energy (J) on three targets (floor, chest height, in front of the
// waist), 2000 cycles at most per episode, so one evaluation is three episodes.
//
//   BM_Evaluations/threads:N   GainProblem::evaluate_all() on 16 random-gene individuals (fixed seed) on N
//                              threads; items_per_second is candidate evaluations per second, and
//                              threads:2 / threads:1 is the parallel speed-up.
//   BM_Evaluations/energy_preset/threads:N
//                              the same on the energy preset's problem (runs/configs/energy.json:
//                              the hrp2_train scenario, six targets with and without a locked
//                              elbow, so twelve episodes an evaluation, and the energy fitness).
//   BM_Optimizer/<name>/seed:S one optimisation run (Iterations(1)), from a population of 16 that
//                              holds the default gains and 15 uniform random gene vectors:
//       ga      our GA (Ga: start, then step until finished): population 16, 10
//               generations, the other GaSettings at their defaults (2 elites, so 14 children a
//               generation): B = 16 + 10 x 14 = 156 evaluations, evaluated on 2 threads.
//       sga, cmaes, pso   pagmo2 (population 16, their default parameters; cmaes with
//               force_bounds so that it never evaluates outside the bounds) on a pagmo::problem
//               wrapping the same GainProblem, for as many generations as reach B (9: 160
//               evaluations). pagmo's algorithms call the fitness one candidate after another
//               (only its bfe, unused here, evaluates in batches), so they run serially.
//
// Fairness: final_fitness is, for every optimiser, the best fitness among its first B
// evaluations (for pagmo, read off the evaluation trace; the GA's champion after its last
// generation is the best of its B evaluations, thanks to elitism). Compare optimisers on it, at
// equal evaluations and equal seeds; compare wall times separately (the GA's uses 2 threads,
// pagmo's one, and pagmo makes a few evaluations past B). The same seed does not give the same
// random initial members to both libraries: each draws them with its own generator.
//
// After the benchmarks the program prints both tables with the full precision of the values.
//
// Run (Release build):
//   build/tests/bench/jointly_evolve_bench
#include "support/hrp2_gain_problem.hpp"

#include <jointly/evolve/ga.hpp>
#include <jointly/evolve/problem.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/robots/robot.hpp>

#include <benchmark/benchmark.h>

#ifdef JOINTLY_HAVE_PAGMO
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace jointly {
namespace {

constexpr int kPopulation = 16;
constexpr int kGenerations = 10;
constexpr int kGaThreads = 2;
constexpr unsigned kSeeds[] = {1, 2, 3, 4, 5};

struct Hrp2Fitness : testing::Hrp2GainProblem {
  Hrp2Fitness()
      : Hrp2GainProblem(testing::few_targets("evolve_bench", {Vec3(0.25, -0.15, 0.05), Vec3(0.3, -0.3, 0.8),
                                                               Vec3(0.15, 0.05, 0.35)}),
                        FitnessKind::energy) {}
};

const Hrp2Fitness& hrp2() {
  static const Hrp2Fitness f;
  return f;
}

struct EnergyPreset : testing::Hrp2GainProblem {
  EnergyPreset()
      : Hrp2GainProblem(load_scenario(JOINTLY_CONFIGS "/scenarios/hrp2_train.json"), FitnessKind::energy) {}
};

const EnergyPreset& energy_preset() {
  static const EnergyPreset f;
  return f;
}

GaSettings ga_settings() {
  GaSettings s;
  s.population = kPopulation;
  s.generations = kGenerations;
  return s;
}

// The GA's budget, which every optimiser is judged at.
long budget() {
  const GaSettings s = ga_settings();
  return s.population + static_cast<long>(s.generations) * (s.population - std::clamp(s.elites, 0, s.population));
}

// ---------------------------------------------------------------------------------------------
// Evaluation throughput.

struct ThroughputResult {
  std::string problem;
  int threads;
  double per_second;
};
std::vector<ThroughputResult> throughput_results;

void BM_Evaluations(benchmark::State& state, const GainProblem& problem, const char* name) {
  const int threads = static_cast<int>(state.range(0));
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> gene(problem.lower(), problem.upper());
  std::vector<Individual> population(kPopulation);
  for (Individual& i : population) {
    i.genes.resize(problem.dimension());
    for (double& g : i.genes) g = gene(rng);
  }
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    problem.evaluate_all(population, threads);
    benchmark::DoNotOptimize(population.data());
    benchmark::ClobberMemory();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto evaluations = static_cast<std::int64_t>(state.iterations()) * kPopulation;
  state.SetItemsProcessed(evaluations);
  throughput_results.push_back({name, threads, static_cast<double>(evaluations) / seconds});
}
BENCHMARK_CAPTURE(BM_Evaluations, three_targets, hrp2().problem, "three targets, 3 episodes each")
    ->Name("BM_Evaluations")->ArgName("threads")->Arg(1)->Arg(2)->Iterations(6)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Evaluations, energy_preset, energy_preset().problem, "the energy preset, 12 episodes each")
    ->ArgName("threads")->Arg(1)->Arg(2)->Iterations(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------------------------------------
// Optimisers at equal budget.

struct OptimizerResult {
  std::string optimizer;
  unsigned seed;
  double fitness_at_budget;  // best of the first B evaluations
  long evaluations;          // made in all
  double wall_s;
  std::string evaluation;    // how the candidates were evaluated
};
std::vector<OptimizerResult> optimizer_results;

void report(benchmark::State& state, OptimizerResult r) {
  state.counters["final_fitness"] = r.fitness_at_budget;
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["budget"] = static_cast<double>(budget());
  state.SetLabel(r.evaluation);
  optimizer_results.push_back(std::move(r));
}

void BM_OptimizerGa(benchmark::State& state, unsigned seed) {
  const Hrp2Fitness& f = hrp2();
  const GaSettings settings = ga_settings();
  Ga ga(f.problem, settings, seed, {f.default_genes});
  double wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    ga = Ga(f.problem, settings, seed, {f.default_genes});
    ga.start(kGaThreads);
    while (!ga.finished()) ga.step(kGaThreads);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (ga.evaluations() != budget()) state.SkipWithError("the GA's evaluation count is not the budget");
  report(state, {"ga", seed, ga.champion().evaluation.fitness, ga.evaluations(), wall,
                 "evaluate_all on " + std::to_string(kGaThreads) + " threads"});
}

#ifdef JOINTLY_HAVE_PAGMO

// Every fitness pagmo asked for, in order (pagmo evaluates serially).
struct Trace {
  std::vector<double> fitness;
  double best_of_first(long n) const {
    double best = std::numeric_limits<double>::infinity();
    for (long k = 0; k < std::min<long>(n, static_cast<long>(fitness.size())); ++k) best = std::min(best, fitness[k]);
    return best;
  }
};

// The GainProblem as a pagmo user-defined problem (pagmo wants it default-constructible and
// copies it, hence the pointers).
struct PagmoGainProblem {
  const GainProblem* problem = nullptr;
  std::shared_ptr<Trace> trace;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const double f = problem->evaluate(x).fitness;
    trace->fitness.push_back(f);
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(problem->dimension(), problem->lower()),
            pagmo::vector_double(problem->dimension(), problem->upper())};
  }
  std::string get_name() const { return "jointly HRP-2 gains (energy)"; }
};

unsigned pagmo_generations() {
  return static_cast<unsigned>((budget() - kPopulation + kPopulation - 1) / kPopulation);
}

pagmo::algorithm pagmo_algorithm(const std::string& name, unsigned seed) {
  const unsigned gen = pagmo_generations();
  if (name == "sga")
    return pagmo::algorithm(pagmo::sga(gen, .90, 1., .02, 1., 2u, "exponential", "polynomial", "tournament", seed));
  if (name == "cmaes")
    return pagmo::algorithm(pagmo::cmaes(gen, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, false, /*force_bounds=*/true, seed));
  return pagmo::algorithm(pagmo::pso(gen, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed));
}

void BM_OptimizerPagmo(benchmark::State& state, std::string name, unsigned seed) {
  const Hrp2Fitness& f = hrp2();
  auto trace = std::make_shared<Trace>();
  double wall = 0;
  for (auto _ : state) {
    trace->fitness.clear();
    const auto start = std::chrono::steady_clock::now();
    const pagmo::problem problem{PagmoGainProblem{&f.problem, trace}};
    pagmo::population population(problem, 0u, seed);
    population.push_back(f.default_genes);  // the same fair start as the GA's
    for (int k = 1; k < kPopulation; ++k) population.push_back(population.random_decision_vector());
    population = pagmo_algorithm(name, seed).evolve(population);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  report(state, {"pagmo " + name, seed, trace->best_of_first(budget()), static_cast<long>(trace->fitness.size()), wall,
                 "serial (pagmo calls the fitness one by one; no bfe)"});
}

#endif

void register_optimizers() {
  for (const unsigned seed : kSeeds) {
    const std::string suffix = "/seed:" + std::to_string(seed);
    benchmark::RegisterBenchmark(("BM_Optimizer/ga" + suffix).c_str(), BM_OptimizerGa, seed)
        ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
#ifdef JOINTLY_HAVE_PAGMO
    for (const char* name : {"sga", "cmaes", "pso"})
      benchmark::RegisterBenchmark(("BM_Optimizer/" + std::string(name) + suffix).c_str(), BM_OptimizerPagmo,
                                   std::string(name), seed)
          ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
#endif
  }
}

void print_tables() {
  if (!throughput_results.empty()) {
    std::printf("\nEvaluations per second (%d candidates):\n", kPopulation);
    double one = 0;
    for (const ThroughputResult& r : throughput_results) {
      if (r.threads == 1) one = r.per_second;
      std::printf("  %s  threads:%d  %8.2f evals/s", r.problem.c_str(), r.threads, r.per_second);
      if (r.threads > 1 && one > 0) std::printf("  speed-up %.2fx", r.per_second / one);
      std::printf("\n");
    }
  }
  if (!optimizer_results.empty()) {
    std::printf("\nOptimisers at equal budget B = %ld evaluations (final fitness: best of the first B; energy, J):\n",
                budget());
    std::printf("  %-12s %4s %22s %11s %9s  %s\n", "optimizer", "seed", "final fitness", "evaluations", "wall s",
                "evaluation");
    for (const OptimizerResult& r : optimizer_results)
      std::printf("  %-12s %4u %22.17g %11ld %9.2f  %s\n", r.optimizer.c_str(), r.seed, r.fitness_at_budget,
                  r.evaluations, r.wall_s, r.evaluation.c_str());
    // The spread between seeds is wide at this budget: compare the optimisers on their means.
    std::printf("\n  %-12s %22s %9s\n", "optimizer", "mean final fitness", "seeds");
    std::vector<std::string> names;
    for (const OptimizerResult& r : optimizer_results)
      if (std::find(names.begin(), names.end(), r.optimizer) == names.end()) names.push_back(r.optimizer);
    for (const std::string& name : names) {
      double sum = 0;
      int n = 0;
      for (const OptimizerResult& r : optimizer_results)
        if (r.optimizer == name) sum += r.fitness_at_budget, ++n;
      std::printf("  %-12s %22.6g %9d\n", name.c_str(), sum / n, n);
    }
#ifndef JOINTLY_HAVE_PAGMO
    std::printf("  (built without pagmo2: scripts/setup --bench installs it)\n");
#endif
  }
}

}  // namespace
}  // namespace jointly

int main(int argc, char** argv) {
  jointly::register_optimizers();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  jointly::print_tables();
  benchmark::Shutdown();
  return 0;
}
