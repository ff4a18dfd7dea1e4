// The only file that includes pagmo (and through it Boost): its headers are heavy, and every
// build of jointly compiles this file once.
#include <jointly/evolve/pagmo_optimizer.hpp>

#include <jointly/core/error.hpp>
#include <jointly/robots/json_input.hpp>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <pagmo/utils/hypervolume.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace jointly {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Thrown by the evaluation that would exceed the budget; ends the run where it is.
struct BudgetSpent {};

// pagmo's seeds are 32 bits: fold the upper half in so that every bit of the run seed counts.
unsigned pagmo_seed(std::uint64_t seed) { return static_cast<unsigned>((seed ^ (seed >> 32)) & 0xffffffffULL); }

// One generation a call (gen = 1), memory on where the algorithm has it, no stopping on its own
// tolerances (the budget stops the run); otherwise pagmo's default parameters. Left out: the
// algorithms whose state does not survive from one call to the next (GWO's exploration factor
// falls over one call's generations, the bee colony's scouts count trials within one call,
// simulated annealing and IHS follow schedules over one call). CMA-ES and xNES
// are held within the bounds (force_bounds), as every other algorithm is by construction.
pagmo::algorithm pagmo_algorithm(const std::string& name, unsigned seed) {
  if (name == "sga") return pagmo::algorithm{pagmo::sga(1u, .90, 1., 0.02, 1., 2u, "exponential", "polynomial", "tournament", seed)};
  if (name == "de") return pagmo::algorithm{pagmo::de(1u, 0.8, 0.9, 2u, 0., 0., seed)};
  if (name == "sade") return pagmo::algorithm{pagmo::sade(1u, 2u, 1u, 0., 0., true, seed)};
  if (name == "pso") return pagmo::algorithm{pagmo::pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed)};
  if (name == "pso_gen") return pagmo::algorithm{pagmo::pso_gen(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed)};
  if (name == "cmaes") return pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 0., 0., true, true, seed)};
  if (name == "xnes") return pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, -1, 0., 0., true, true, seed)};
  if (name == "nsga2") return pagmo::algorithm{pagmo::nsga2(1u, 0.95, 10., 0.01, 50., seed)};
  throw InputError("optimizer.algorithm: unknown pagmo algorithm '" + name + "' (" + pagmo_algorithm_list() + ")");
}

// pagmo's message without the function and file it adds: the text after "what: ".
std::string pagmo_message(const std::exception& e) {
  std::string m = e.what();
  if (const auto at = m.rfind("what: "); at != std::string::npos) m = m.substr(at + 6);
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  std::replace(m.begin(), m.end(), '\n', ' ');
  return m;
}

std::size_t kind_index(FitnessKind kind) {
  return static_cast<std::size_t>(std::find(kFitnessKinds.begin(), kFitnessKinds.end(), kind) - kFitnessKinds.begin());
}

}  // namespace

// What a run has evaluated, and pagmo's algorithm and population. The user problem and the batch
// evaluator below reach it through a pointer: pagmo copies both.
struct PagmoRun {
  PagmoRun(Problem problem, std::uint64_t seed, Genes start, long budget)
      : problem(std::move(problem)), seed(seed), start(std::move(start)), budget(budget) {}

  Problem problem;
  std::vector<std::size_t> objectives;  // indices into fitness_by_kind; empty: the fitness
  std::uint64_t seed;
  Genes start;
  long budget;
  int threads = 1;
  long evaluations = 0;
  bool have_champion = false;
  Individual champion;
  Individual first;
  std::vector<Individual> front;
  std::vector<std::vector<double>> front_values;  // front[k]'s objectives
  pagmo::algorithm algorithm;
  pagmo::population population;

  std::vector<double> values(const Evaluation& e) const {
    if (objectives.empty()) return {e.fitness};
    std::vector<double> v;
    for (std::size_t k : objectives) v.push_back(e.fitness_by_kind[k]);
    return v;
  }

  // What pagmo sees: a NaN is +inf, worse than anything.
  pagmo::vector_double pagmo_values(const Evaluation& e) const {
    std::vector<double> v = values(e);
    for (double& x : v)
      if (std::isnan(x)) x = kInfinity;
    return v;
  }

  void keep(const Individual& i) {
    if (evaluations == 1) first = i;
    if (!have_champion || better_fitness(i.evaluation.fitness, champion.evaluation.fitness)) {
      champion = i;
      have_champion = true;
    }
    if (objectives.empty()) return;
    const std::vector<double> v = values(i.evaluation);
    for (const std::vector<double>& other : front_values)
      if (other == v || dominates(other, v)) return;
    for (std::size_t k = front.size(); k-- > 0;) {
      if (dominates(v, front_values[k])) {
        front.erase(front.begin() + static_cast<std::ptrdiff_t>(k));
        front_values.erase(front_values.begin() + static_cast<std::ptrdiff_t>(k));
      }
    }
    front.push_back(i);
    front_values.push_back(v);
  }

  // Evaluates as many of `batch` as the budget allows, in one batch, and keeps them; BudgetSpent
  // when not all of them could be.
  void evaluate(std::vector<Individual>& batch) {
    const std::size_t allowed = static_cast<std::size_t>(std::max(0L, budget - evaluations));
    const bool all = batch.size() <= allowed;
    if (!all) batch.resize(allowed);
    problem.evaluate_all(batch, threads);
    for (const Individual& i : batch) {
      ++evaluations;
      keep(i);
    }
    if (!all) throw BudgetSpent{};
  }
};

namespace {

// Our Problem as pagmo's user-defined problem.
struct PagmoProblem {
  PagmoRun* run = nullptr;
  std::size_t dimension = 1;
  double lower = 0, upper = 1;
  std::size_t objectives = 1;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    std::vector<Individual> one{{x, {}}};
    run->evaluate(one);
    return run->pagmo_values(one.front().evaluation);
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, lower), pagmo::vector_double(dimension, upper)};
  }
  pagmo::vector_double::size_type get_nobj() const { return objectives; }
  std::string get_name() const { return "jointly problem"; }
};

// pagmo's batch evaluation: the whole batch through Problem::evaluate_all.
struct PagmoBatch {
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& xs) const {
    PagmoRun& run = *p.extract<PagmoProblem>()->run;
    const std::size_t n = p.get_nx();
    std::vector<Individual> batch;
    for (std::size_t k = 0; k < xs.size(); k += n) batch.push_back({Genes(xs.begin() + k, xs.begin() + k + n), {}});
    run.evaluate(batch);
    pagmo::vector_double fs;
    for (const Individual& i : batch) {
      const pagmo::vector_double f = run.pagmo_values(i.evaluation);
      fs.insert(fs.end(), f.begin(), f.end());
    }
    return fs;
  }
  std::string get_name() const { return "jointly batch evaluation"; }
};

// The mean of the population's first objective.
double population_mean(const pagmo::population& population) {
  double sum = 0;
  for (const pagmo::vector_double& f : population.get_f()) sum += f.front();
  return sum / static_cast<double>(population.size());
}

void take_batch(pagmo::algorithm& algorithm) {
  if (auto* a = algorithm.extract<pagmo::pso_gen>()) a->set_bfe(pagmo::bfe{PagmoBatch{}});
  if (auto* a = algorithm.extract<pagmo::nsga2>()) a->set_bfe(pagmo::bfe{PagmoBatch{}});
}

// A problem of the same shape that costs nothing, for pagmo's checks of the settings.
struct StandIn {
  std::size_t dimension = 1, objectives = 1;
  double lower = 0, upper = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    pagmo::vector_double f(objectives);
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = x[k % x.size()] * (k % 2 ? -1 : 1);
    return f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, lower), pagmo::vector_double(dimension, upper)};
  }
  pagmo::vector_double::size_type get_nobj() const { return objectives; }
};

std::string at(const std::string& where, const char* key) { return where.empty() ? key : key_path(where, key); }

}  // namespace

void check_pagmo_settings(const PagmoSettings& settings, std::size_t dimension, std::size_t objectives,
                          const std::string& where) {
  const bool several = objectives > 1;
  const auto& names = pagmo_algorithms();
  const std::string& name = settings.algorithm;
  if (several && name != "nsga2")
    throw InputError(at(where, "optimizer.algorithm") + ": several objectives need pagmo's nsga2, not '" + name + "'");
  if (!several && std::find(names.begin(), names.end(), name) == names.end())
    throw InputError(at(where, "optimizer.algorithm") + ": unknown pagmo algorithm '" + name + "' (" + pagmo_algorithm_list() +
                     (name == "nsga2" ? "; nsga2 needs several objectives)" : ")"));
  if (settings.evaluations < settings.population)
    throw InputError(at(where, "population") + ": a budget of " + std::to_string(settings.evaluations) +
                     " evaluations is less than the first population of " + std::to_string(settings.population));
  // One generation on the stand-in: pagmo refuses there a population it cannot work with.
  pagmo::algorithm algorithm = pagmo_algorithm(name, 0);
  pagmo::population trial(StandIn{std::max<std::size_t>(1, dimension), std::max<std::size_t>(1, objectives), 0, 1},
                          static_cast<pagmo::population::size_type>(settings.population), 0u);
  try {
    algorithm.evolve(trial);
  } catch (const std::invalid_argument& e) {
    throw InputError(at(where, "population") + ": pagmo's " + name + " cannot run with " +
                     std::to_string(settings.population) + " individuals: " + pagmo_message(e));
  }
}

const std::vector<std::string>& pagmo_algorithms() {
  static const std::vector<std::string> names = {"sga", "de", "sade", "pso", "pso_gen", "cmaes", "xnes"};
  return names;
}

std::string pagmo_algorithm_list() {
  std::string list;
  for (const std::string& name : pagmo_algorithms()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool strictly = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!(a[k] <= b[k])) return false;
    strictly = strictly || a[k] < b[k];
  }
  return strictly;
}

double hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& reference) {
  std::vector<pagmo::vector_double> inside;
  for (const std::vector<double>& p : points)
    if (dominates(p, reference)) inside.push_back(p);
  if (inside.empty()) return 0;
  return pagmo::hypervolume(inside, true).compute(reference);
}

PagmoOptimizer::PagmoOptimizer(Problem problem, PagmoSettings settings, std::uint64_t seed, Genes start,
                               std::vector<FitnessKind> objectives)
    : settings_(std::move(settings)), objectives_(std::move(objectives)) {
  const bool several = objectives_.size() > 1;
  check_pagmo_settings(settings_, problem.dimension(), objectives_.size(), "");
  if (problem.resamples())
    throw InputError("optimizer: pagmo's algorithms keep their population's fitness from one generation to the next; "
                     "episodes resampled every generation need the GA");
  if (start.size() != problem.dimension())
    throw std::invalid_argument("PagmoOptimizer: start has " + std::to_string(start.size()) + " genes, the problem " +
                                std::to_string(problem.dimension()));
  for (double& g : start) g = std::clamp(g, problem.lower(), problem.upper());
  run_ = std::make_unique<PagmoRun>(std::move(problem), seed, std::move(start), settings_.evaluations);
  if (several)
    for (FitnessKind kind : objectives_) run_->objectives.push_back(kind_index(kind));
  run_->algorithm = pagmo_algorithm(settings_.algorithm, pagmo_seed(seed));
  take_batch(run_->algorithm);
}

PagmoOptimizer::~PagmoOptimizer() = default;
PagmoOptimizer::PagmoOptimizer(PagmoOptimizer&&) noexcept = default;
PagmoOptimizer& PagmoOptimizer::operator=(PagmoOptimizer&&) noexcept = default;

const Problem& PagmoOptimizer::problem() const { return run_->problem; }
const Individual& PagmoOptimizer::champion() const { return run_->champion; }
const Individual& PagmoOptimizer::first() const { return run_->first; }

std::vector<double> PagmoOptimizer::objective_values(const Evaluation& e) const { return run_->values(e); }

std::vector<Individual> PagmoOptimizer::front() const {
  std::vector<std::size_t> order(run_->front.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return run_->front_values[a][0] < run_->front_values[b][0]; });
  std::vector<Individual> sorted;
  for (std::size_t k : order) sorted.push_back(run_->front[k]);
  return sorted;
}

void PagmoOptimizer::start(int threads) {
  PagmoRun& r = *run_;
  r.threads = threads;
  std::mt19937_64 rng(r.seed);
  std::vector<Individual> first{{r.start, {}}};
  for (int k = 1; k < settings_.population; ++k) {
    Genes genes(r.problem.dimension());
    for (double& g : genes) g = std::uniform_real_distribution<double>(r.problem.lower(), r.problem.upper())(rng);
    first.push_back({std::move(genes), {}});
  }
  r.problem.draw(0);
  r.evaluate(first);  // the budget is at least the population
  const std::size_t nobj = std::max<std::size_t>(1, r.objectives.size());
  r.population = pagmo::population(
      PagmoProblem{&r, r.problem.dimension(), r.problem.lower(), r.problem.upper(), nobj}, 0u, pagmo_seed(r.seed) ^ 1u);
  for (const Individual& i : first) r.population.push_back(i.genes, r.pagmo_values(i.evaluation));
  const double best = r.champion.evaluation.fitness;
  history_.push_back({0, r.evaluations, best, population_mean(r.population), r.champion.evaluation});
  recorded(history_.back());
}

bool PagmoOptimizer::finished() const { return done_ || run_->evaluations >= settings_.evaluations; }

void PagmoOptimizer::step(int threads) {
  PagmoRun& r = *run_;
  r.threads = threads;
  const long before = r.evaluations;
  try {
    r.population = r.algorithm.evolve(r.population);
  } catch (const BudgetSpent&) {
    done_ = true;
  }
  if (r.evaluations == before) {  // the algorithm stopped on its own
    done_ = true;
    return;
  }
  const double best = r.champion.evaluation.fitness;
  history_.push_back({static_cast<int>(history_.size()), r.evaluations, best, population_mean(r.population),
                      r.champion.evaluation});
  recorded(history_.back());
}

}  // namespace jointly
