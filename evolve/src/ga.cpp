#include <jointly/evolve/ga.hpp>

#include <jointly/evolve/islands.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace jointly {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Fresh distributions for every draw, so that the generator alone is the state to checkpoint.
double gaussian(std::mt19937_64& rng, double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng); }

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

Genes child_of(const Problem& problem, const GaSettings& settings, const std::vector<Individual>& population,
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

int elite_count(const GaSettings& settings) { return std::clamp(settings.elites, 0, settings.population); }

}  // namespace

Ga::Ga(Problem problem, GaSettings settings, std::uint64_t seed, std::vector<Genes> seeds)
    : problem_(std::move(problem)), settings_(settings), seed_(seed), seeds_(std::move(seeds)) {}

void Ga::start(int threads) {
  GaState s;
  s.rng.seed(seed_);
  for (int k = 0; k < settings_.population; ++k) {
    Genes genes(problem_.dimension());
    if (k < static_cast<int>(seeds_.size())) {
      genes = seeds_[k];
    } else {
      for (double& g : genes) g = uniform(s.rng, problem_.lower(), problem_.upper());
    }
    s.population.push_back({genes, {}});
  }
  problem_.draw(0);
  problem_.evaluate_all(s.population, threads);
  s.evaluations = settings_.population;
  sort_by_fitness(s.population);
  s.history.push_back(record(s));
  state_ = std::move(s);
  recorded(state_.history.back());
}

bool Ga::finished() const {
  const GaState& s = state_;
  return s.generation >= settings_.generations ||
         (settings_.max_evaluations > 0 && s.evaluations >= settings_.max_evaluations) ||
         (settings_.stall_generations > 0 && s.stalled >= settings_.stall_generations);
}

void Ga::step(int threads) {
  GaState& s = state_;
  const int elites = elite_count(settings_);
  std::vector<Individual> children;
  for (int k = elites; k < settings_.population; ++k) children.push_back({child_of(problem_, settings_, s.population, s.rng), {}});
  const double previous_best = s.population.front().evaluation.fitness;
  s.population.resize(elites);
  if (problem_.resamples()) {
    // The elites meet this generation's episodes too: their last fitness was on other ones.
    problem_.draw(s.generation + 1);
    children.insert(children.begin(), s.population.begin(), s.population.end());
    s.population.clear();
  }
  problem_.evaluate_all(children, threads);
  s.evaluations += static_cast<long>(children.size());
  s.population.insert(s.population.end(), children.begin(), children.end());
  sort_by_fitness(s.population);
  ++s.generation;
  s.stalled = s.population.front().evaluation.fitness < previous_best ? 0 : s.stalled + 1;
  s.history.push_back(record(s));
  recorded(s.history.back());
}

int Ga::immigrate(std::vector<Individual> arrivals, int count) {
  return take_migrants(state_.population, std::move(arrivals), count);
}

long Ga::evaluations_after(long generation) const {
  const int per_generation = settings_.population - (problem_.resamples() ? 0 : elite_count(settings_));
  return settings_.population + generation * per_generation;
}

long Ga::budget() const {
  const long all = evaluations_after(settings_.generations);
  return settings_.max_evaluations > 0 ? std::min(all, settings_.max_evaluations) : all;
}

Json ga_state_json(const GaState& s) {
  std::ostringstream rng;
  rng << s.rng;
  Json population = Json::array();
  for (const Individual& i : s.population) population.push_back(individual_json(i));
  return {{"generation", s.generation}, {"evaluations", s.evaluations}, {"stalled", s.stalled},
          {"rng", rng.str()},           {"population", population},     {"history", history_json(s.history)}};
}

GaState ga_state_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"generation", "evaluations", "stalled", "rng", "population", "history"});
  auto integer = [&](const char* key, long long high) { return integer_within(required(j, key, where), key_path(where, key), 0, high); };
  GaState s;
  s.generation = static_cast<int>(integer("generation", std::numeric_limits<int>::max()));
  s.evaluations = static_cast<long>(integer("evaluations", std::numeric_limits<long>::max()));
  s.stalled = static_cast<int>(integer("stalled", s.generation));
  std::istringstream rng(text(required(j, "rng", where), key_path(where, "rng")));
  rng >> s.rng;
  if (!rng) throw InputError(key_path(where, "rng") + ": not a generator state");
  const std::string population_where = key_path(where, "population");
  const Json& population = array(required(j, "population", where), population_where, "individuals");
  for (std::size_t k = 0; k < population.size(); ++k) {
    s.population.push_back(individual_from_json(population[k], key_path(population_where, "[" + std::to_string(k) + "]")));
  }
  s.history = history_from_json(required(j, "history", where), key_path(where, "history"));
  return s;
}

Json Ga::state_json() const { return ga_state_json(state_); }

void Ga::restore(const Json& json, const std::string& where) {
  GaState s = ga_state_from_json(json, where);
  auto refuse = [&where](const std::string& key, const std::string& why) { throw InputError(key_path(where, key) + ": " + why); };
  if (s.generation > settings_.generations)
    refuse("generation", std::to_string(s.generation) + " is beyond the run's " + std::to_string(settings_.generations) + " generations");
  if (s.evaluations != evaluations_after(s.generation))
    refuse("evaluations", "a run at generation " + std::to_string(s.generation) + " has made " +
                              std::to_string(evaluations_after(s.generation)) + ", not " + std::to_string(s.evaluations));
  if (s.population.size() != static_cast<std::size_t>(settings_.population))
    refuse("population", "expected " + std::to_string(settings_.population) + " individuals, got " + std::to_string(s.population.size()));
  for (std::size_t k = 0; k < s.population.size(); ++k) {
    const std::string at = "population[" + std::to_string(k) + "]";
    const Individual& i = s.population[k];
    if (i.genes.size() != problem_.dimension())
      refuse(at + ".genes", "expected " + std::to_string(problem_.dimension()) + " genes, got " + std::to_string(i.genes.size()));
    for (std::size_t g = 0; g < i.genes.size(); ++g)
      if (i.genes[g] < problem_.lower() || i.genes[g] > problem_.upper())
        refuse(at + ".genes[" + std::to_string(g) + "]", "not " + range_words(problem_.lower(), problem_.upper()));
    if (k > 0 && i.evaluation.fitness < s.population[k - 1].evaluation.fitness)
      refuse(at + ".evaluation.fitness", "the population is not sorted by fitness, the champion first");
  }
  if (s.history.size() != static_cast<std::size_t>(s.generation) + 1)
    refuse("history", "expected " + std::to_string(s.generation + 1) + " records, got " + std::to_string(s.history.size()));
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    const std::string at = "history[" + std::to_string(k) + "]";
    if (s.history[k].generation != static_cast<int>(k)) refuse(at + ".generation", "expected " + std::to_string(k));
    if (s.history[k].evaluations != evaluations_after(static_cast<long>(k)))
      refuse(at + ".evaluations", "expected " + std::to_string(evaluations_after(static_cast<long>(k))));
  }
  if (s.history.back().best != s.population.front().evaluation.fitness)
    refuse("history", "its last best fitness is not the champion's");
  problem_.draw(s.generation);  // the episodes the population was last scored on
  state_ = std::move(s);
}

}  // namespace jointly
