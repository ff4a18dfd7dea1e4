#include <jointly/evolve/ga.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace jointly {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Fresh distributions for every draw, so that the generator alone is the state to checkpoint.
double gaussian(std::mt19937_64& rng, double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng); }

// Champion first; ties keep the earlier individual.
void sort_by_fitness(std::vector<Individual>& population) {
  std::stable_sort(population.begin(), population.end(), [](const Individual& a, const Individual& b) {
    return a.evaluation.fitness < b.evaluation.fitness;
  });
}

GenerationRecord record(const GaState& s) {
  double mean = 0;
  for (const Individual& i : s.population) mean += i.evaluation.fitness;
  mean /= static_cast<double>(s.population.size());
  return {s.generation, s.evaluations, s.population.front().evaluation.fitness, mean, s.population.front().evaluation};
}

const Individual& tournament(const std::vector<Individual>& population, int size, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, population.size() - 1);
  std::size_t best = pick(rng);
  for (int k = 1; k < size; ++k) {
    const std::size_t other = pick(rng);
    if (population[other].evaluation.fitness < population[best].evaluation.fitness) best = other;
  }
  return population[best];
}

// Mirrors a gene back into [lo, hi] (keeps the mutation's distribution near the bounds).
double reflect(double x, double lo, double hi) {
  const double range = hi - lo;
  double t = std::fmod(x - lo, 2 * range);
  if (t < 0) t += 2 * range;
  return lo + (t <= range ? t : 2 * range - t);
}

Genes child_of(const GainProblem& problem, const GaSettings& settings, const std::vector<Individual>& population,
               std::mt19937_64& rng) {
  const Genes& a = tournament(population, settings.tournament, rng).genes;
  const Genes& b = tournament(population, settings.tournament, rng).genes;
  const double lo = problem.lower(), hi = problem.upper(), sigma = settings.mutation_sigma * (hi - lo);
  Genes child = a;
  if (uniform(rng, 0, 1) < settings.crossover_rate) {
    for (std::size_t g = 0; g < child.size(); ++g) {  // BLX-0.5: uniform on the parents' interval, widened by half
      const double low = std::min(a[g], b[g]), span = std::abs(a[g] - b[g]);
      if (span > 0) child[g] = uniform(rng, low - 0.5 * span, low + 1.5 * span);
    }
  }
  for (double& gene : child) {
    if (uniform(rng, 0, 1) < settings.mutation_rate) gene += gaussian(rng, sigma);
    gene = reflect(gene, lo, hi);
  }
  return child;
}

}  // namespace

GaState ga_start(const GainProblem& problem, const GaSettings& settings, std::uint64_t seed,
                 const std::vector<Genes>& seeds, int threads) {
  GaState s;
  s.rng.seed(seed);
  for (int k = 0; k < settings.population; ++k) {
    Genes genes(problem.dimension());
    if (k < static_cast<int>(seeds.size())) {
      genes = seeds[k];
    } else {
      for (double& g : genes) g = uniform(s.rng, problem.lower(), problem.upper());
    }
    s.population.push_back({genes, {}});
  }
  evaluate_all(problem, s.population, threads);
  s.evaluations = settings.population;
  sort_by_fitness(s.population);
  s.history.push_back(record(s));
  return s;
}

bool ga_finished(const GaState& s, const GaSettings& settings) {
  return s.generation >= settings.generations || (settings.max_evaluations > 0 && s.evaluations >= settings.max_evaluations) ||
         (settings.stall_generations > 0 && s.stalled >= settings.stall_generations);
}

void ga_generation(const GainProblem& problem, const GaSettings& settings, GaState& s, int threads) {
  const int elites = std::clamp(settings.elites, 0, settings.population);
  std::vector<Individual> children;
  for (int k = elites; k < settings.population; ++k) children.push_back({child_of(problem, settings, s.population, s.rng), {}});
  evaluate_all(problem, children, threads);
  s.evaluations += static_cast<long>(children.size());
  const double previous_best = s.population.front().evaluation.fitness;
  s.population.resize(elites);  // the elites survive, unevaluated again: a fitness never changes
  s.population.insert(s.population.end(), children.begin(), children.end());
  sort_by_fitness(s.population);
  ++s.generation;
  s.stalled = s.population.front().evaluation.fitness < previous_best ? 0 : s.stalled + 1;
  s.history.push_back(record(s));
}

namespace {

Json evaluation_state_json(const Evaluation& e) {
  return {{"fitness", e.fitness}, {"worst", e.worst}, {"episodes", e.episodes}, {"reached", e.reached},
          {"metrics", metrics_json(e.mean)}, {"fitness_by_kind", e.fitness_by_kind}};
}

Evaluation evaluation_from_json(const Json& j) {
  const Json& m = j.at("metrics");
  return {j.at("fitness").get<double>(), j.at("worst").get<double>(), j.at("episodes").get<int>(), j.at("reached").get<int>(),
          {m.at("time_s").get<double>(), m.at("distance_m").get<double>(), m.at("energy_J").get<double>(),
           m.at("smoothness").get<double>()},
          j.at("fitness_by_kind").get<std::array<double, 3>>()};
}

Json individual_json(const Individual& i) { return {{"genes", i.genes}, {"evaluation", evaluation_state_json(i.evaluation)}}; }

}  // namespace

Json ga_state_json(const GaState& s) {
  std::ostringstream rng;
  rng << s.rng;
  Json population = Json::array(), history = Json::array();
  for (const Individual& i : s.population) population.push_back(individual_json(i));
  for (const GenerationRecord& r : s.history)
    history.push_back({{"generation", r.generation}, {"evaluations", r.evaluations}, {"best", r.best}, {"mean", r.mean},
                       {"champion", evaluation_state_json(r.champion)}});
  return {{"generation", s.generation}, {"evaluations", s.evaluations}, {"stalled", s.stalled},
          {"rng", rng.str()},           {"population", population},     {"history", history}};
}

GaState ga_state_from_json(const Json& j, const std::string& where) {
  try {
    GaState s;
    s.generation = j.at("generation").get<int>();
    s.evaluations = j.at("evaluations").get<long>();
    s.stalled = j.at("stalled").get<int>();
    std::istringstream rng(j.at("rng").get<std::string>());
    rng >> s.rng;
    if (!rng) throw InputError(where + ": rng: not a generator state");
    for (const Json& i : j.at("population")) s.population.push_back({i.at("genes").get<Genes>(), evaluation_from_json(i.at("evaluation"))});
    for (const Json& r : j.at("history"))
      s.history.push_back({r.at("generation").get<int>(), r.at("evaluations").get<long>(), r.at("best").get<double>(),
                           r.at("mean").get<double>(), evaluation_from_json(r.at("champion"))});
    return s;
  } catch (const Json::exception& e) {
    throw InputError(where + ": not a jointly checkpoint (" + e.what() + ")");
  }
}

}  // namespace jointly
