#include <jointly/evolve/ga.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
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

// Every number finite, every count an integer within its range; `where` names the object.
Evaluation evaluation_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"fitness", "worst", "episodes", "reached", "metrics", "fitness_by_kind"});
  auto number = [&](const Json& object, const char* key, const std::string& at) {
    return finite_number(required(object, key, at), key_path(at, key));
  };
  Evaluation e;
  e.fitness = number(j, "fitness", where);
  e.worst = number(j, "worst", where);
  e.episodes = static_cast<int>(integer_within(required(j, "episodes", where), key_path(where, "episodes"), 0, kMaxEpisodes));
  e.reached = static_cast<int>(integer_within(required(j, "reached", where), key_path(where, "reached"), 0, e.episodes));
  e.mean = metrics_from_json(required(j, "metrics", where), key_path(where, "metrics"));
  const std::string kinds_where = key_path(where, "fitness_by_kind");
  const std::size_t kinds_count = e.fitness_by_kind.size();
  const std::string expected = std::to_string(kinds_count) + " numbers";
  const Json& kinds = array(required(j, "fitness_by_kind", where), kinds_where, expected);
  if (kinds.size() != kinds_count) throw InputError(kinds_where + ": expected " + expected + ", got " + shown(kinds));
  for (std::size_t k = 0; k < kinds_count; ++k)
    e.fitness_by_kind[k] = finite_number(kinds[k], kinds_where + "[" + std::to_string(k) + "]");
  return e;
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
  require_object(j, where, {"generation", "evaluations", "stalled", "rng", "population", "history"});
  auto integer = [&](const Json& object, const char* key, const std::string& at, long long high) {
    return integer_within(required(object, key, at), key_path(at, key), 0, high);
  };
  GaState s;
  s.generation = static_cast<int>(integer(j, "generation", where, std::numeric_limits<int>::max()));
  s.evaluations = static_cast<long>(integer(j, "evaluations", where, std::numeric_limits<long>::max()));
  s.stalled = static_cast<int>(integer(j, "stalled", where, s.generation));
  std::istringstream rng(text(required(j, "rng", where), key_path(where, "rng")));
  rng >> s.rng;
  if (!rng) throw InputError(key_path(where, "rng") + ": not a generator state");
  const std::string population_where = key_path(where, "population");
  const Json& population = array(required(j, "population", where), population_where, "individuals");
  for (std::size_t k = 0; k < population.size(); ++k) {
    const std::string at = key_path(population_where, "[" + std::to_string(k) + "]");
    require_object(population[k], at, {"genes", "evaluation"});
    const std::string genes_where = key_path(at, "genes");
    Individual i;
    for (const Json& g : array(required(population[k], "genes", at), genes_where, "numbers"))
      i.genes.push_back(finite_number(g, genes_where + "[" + std::to_string(i.genes.size()) + "]"));
    i.evaluation = evaluation_from_json(required(population[k], "evaluation", at), key_path(at, "evaluation"));
    s.population.push_back(std::move(i));
  }
  const std::string history_where = key_path(where, "history");
  const Json& history = array(required(j, "history", where), history_where, "generation records");
  for (std::size_t k = 0; k < history.size(); ++k) {
    const std::string at = key_path(history_where, "[" + std::to_string(k) + "]");
    const Json& r = history[k];
    require_object(r, at, {"generation", "evaluations", "best", "mean", "champion"});
    s.history.push_back({static_cast<int>(integer(r, "generation", at, std::numeric_limits<int>::max())),
                         static_cast<long>(integer(r, "evaluations", at, std::numeric_limits<long>::max())),
                         finite_number(required(r, "best", at), key_path(at, "best")),
                         finite_number(required(r, "mean", at), key_path(at, "mean")),
                         evaluation_from_json(required(r, "champion", at), key_path(at, "champion"))});
  }
  return s;
}

namespace {

// Evaluations made once `generation` generations are done: the first population, then the
// children of each generation.
long evaluations_after(const GaSettings& settings, long generation) {
  return settings.population + generation * (settings.population - std::clamp(settings.elites, 0, settings.population));
}

void check_state(const GaState& s, const std::string& where, const GaSettings& settings, const GainProblem& problem) {
  auto refuse = [&where](const std::string& key, const std::string& why) { throw InputError(key_path(where, key) + ": " + why); };
  if (s.generation > settings.generations)
    refuse("generation", std::to_string(s.generation) + " is beyond the run's " + std::to_string(settings.generations) + " generations");
  if (s.evaluations != evaluations_after(settings, s.generation))
    refuse("evaluations", "a run at generation " + std::to_string(s.generation) + " has made " +
                              std::to_string(evaluations_after(settings, s.generation)) + ", not " + std::to_string(s.evaluations));
  if (s.population.size() != static_cast<std::size_t>(settings.population))
    refuse("population", "expected " + std::to_string(settings.population) + " individuals, got " + std::to_string(s.population.size()));
  for (std::size_t k = 0; k < s.population.size(); ++k) {
    const std::string at = "population[" + std::to_string(k) + "]";
    const Individual& i = s.population[k];
    if (i.genes.size() != problem.dimension())
      refuse(at + ".genes", "expected " + std::to_string(problem.dimension()) + " genes, got " + std::to_string(i.genes.size()));
    for (std::size_t g = 0; g < i.genes.size(); ++g)
      if (i.genes[g] < problem.lower() || i.genes[g] > problem.upper())
        refuse(at + ".genes[" + std::to_string(g) + "]", "not " + range_words(problem.lower(), problem.upper()));
    if (k > 0 && i.evaluation.fitness < s.population[k - 1].evaluation.fitness)
      refuse(at + ".evaluation.fitness", "the population is not sorted by fitness, the champion first");
  }
  if (s.history.size() != static_cast<std::size_t>(s.generation) + 1)
    refuse("history", "expected " + std::to_string(s.generation + 1) + " records, got " + std::to_string(s.history.size()));
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    const std::string at = "history[" + std::to_string(k) + "]";
    if (s.history[k].generation != static_cast<int>(k)) refuse(at + ".generation", "expected " + std::to_string(k));
    if (s.history[k].evaluations != evaluations_after(settings, static_cast<long>(k)))
      refuse(at + ".evaluations", "expected " + std::to_string(evaluations_after(settings, static_cast<long>(k))));
  }
  if (s.history.back().best != s.population.front().evaluation.fitness)
    refuse("history", "its last best fitness is not the champion's");
}

}  // namespace

Json ga_checkpoint_json(const GaState& state, const Json& config) {
  return {{"format", kCheckpointFormat}, {"config", config}, {"state", ga_state_json(state)}};
}

GaState read_ga_checkpoint(const Json& checkpoint, const std::string& where, const Json& config, const GaSettings& settings,
                           const GainProblem& problem) {
  const auto format = checkpoint.is_object() ? checkpoint.find("format") : checkpoint.end();
  if (!checkpoint.is_object() || format == checkpoint.end() || *format != kCheckpointFormat)
    throw InputError(where + ": not a jointly GA checkpoint (no \"format\": \"" + std::string(kCheckpointFormat) + "\")");
  require_object(checkpoint, where, {"format", "config", "state"});
  if (required(checkpoint, "config", where) != config)
    throw InputError(where + ": written by a different config or seed; run without --resume, or with the same config");
  const std::string state_where = key_path(where, "state");
  GaState s = ga_state_from_json(required(checkpoint, "state", where), state_where);
  check_state(s, state_where, settings, problem);
  return s;
}

}  // namespace jointly
