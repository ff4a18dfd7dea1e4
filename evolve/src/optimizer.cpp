#include <jointly/evolve/optimizer.hpp>

#include <jointly/core/error.hpp>

#include <limits>

namespace jointly {

std::string Optimizer::format() const { return {}; }

Json Optimizer::state_json() const { throw std::logic_error("this optimiser cannot be paused"); }

void Optimizer::restore(const Json&, const std::string& where) {
  throw InputError(where + ": this optimiser cannot resume from a checkpoint");
}

Json evaluation_state_json(const Evaluation& e) {
  Json j = {{"fitness", e.fitness}, {"worst", e.worst}, {"episodes", e.episodes}, {"reached", e.reached},
            {"metrics", metrics_json(e.mean)}, {"largest_metrics", metrics_json(e.largest)},
            {"fitness_by_kind", e.fitness_by_kind}};
  put_collisions(j, e);
  return j;
}

// Every number finite, every count an integer within its range.
Evaluation evaluation_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"fitness", "worst", "episodes", "reached", "metrics", "largest_metrics", "fitness_by_kind",
                            "collided", "min_clearance_m"});
  auto number = [&](const Json& object, const char* key, const std::string& at) {
    return finite_number(required(object, key, at), key_path(at, key));
  };
  Evaluation e;
  e.fitness = number(j, "fitness", where);
  e.worst = number(j, "worst", where);
  e.episodes = static_cast<int>(integer_within(required(j, "episodes", where), key_path(where, "episodes"), 0, kMaxEpisodes));
  e.reached = static_cast<int>(integer_within(required(j, "reached", where), key_path(where, "reached"), 0, e.episodes));
  e.mean = metrics_from_json(required(j, "metrics", where), key_path(where, "metrics"));
  e.largest = metrics_from_json(required(j, "largest_metrics", where), key_path(where, "largest_metrics"));
  read_collisions(j, where, e);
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

Individual individual_from_json(const Json& j, const std::string& where) {
  require_object(j, where, {"genes", "evaluation"});
  const std::string genes_where = key_path(where, "genes");
  Individual i;
  for (const Json& g : array(required(j, "genes", where), genes_where, "numbers"))
    i.genes.push_back(finite_number(g, genes_where + "[" + std::to_string(i.genes.size()) + "]"));
  i.evaluation = evaluation_from_json(required(j, "evaluation", where), key_path(where, "evaluation"));
  return i;
}

Json history_json(const std::vector<GenerationRecord>& history) {
  Json j = Json::array();
  for (const GenerationRecord& r : history)
    j.push_back({{"generation", r.generation}, {"evaluations", r.evaluations}, {"best", r.best}, {"mean", r.mean},
                 {"champion", evaluation_state_json(r.champion)}});
  return j;
}

std::vector<GenerationRecord> history_from_json(const Json& j, const std::string& where) {
  const Json& history = array(j, where, "generation records");
  std::vector<GenerationRecord> records;
  for (std::size_t k = 0; k < history.size(); ++k) {
    const std::string at = key_path(where, "[" + std::to_string(k) + "]");
    const Json& r = history[k];
    require_object(r, at, {"generation", "evaluations", "best", "mean", "champion"});
    auto integer = [&](const char* key, long long high) { return integer_within(required(r, key, at), key_path(at, key), 0, high); };
    records.push_back({static_cast<int>(integer("generation", std::numeric_limits<int>::max())),
                       static_cast<long>(integer("evaluations", std::numeric_limits<long>::max())),
                       finite_number(required(r, "best", at), key_path(at, "best")),
                       finite_number(required(r, "mean", at), key_path(at, "mean")),
                       evaluation_from_json(required(r, "champion", at), key_path(at, "champion"))});
  }
  return records;
}

}  // namespace jointly
