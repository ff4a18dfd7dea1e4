#include <jointly/runs/run_config.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <filesystem>

namespace jointly {
namespace {

long integer(const Json& value, const std::string& where, long minimum) {
  if (!value.is_number_integer()) throw InputError(where + ": expected an integer, got " + value.dump());
  const long v = value.get<long>();
  if (v < minimum) throw InputError(where + ": must be at least " + std::to_string(minimum) + ", got " + value.dump());
  return v;
}

double fraction(const Json& value, const std::string& where) {
  const double v = finite_number(value, where);
  if (v < 0 || v > 1) throw InputError(where + ": must be within [0, 1], got " + value.dump());
  return v;
}

std::string relative_to(const std::string& dir, const std::string& path) {
  if (path == "hrp2" || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(dir) / path).lexically_normal().string();
}

void read_optimizer(const Json& o, const std::string& where, RunConfig& c) {
  const std::string name_where = key_path(where, "name");
  c.optimizer = text(required(o, "name", where), name_where);
  if (c.optimizer == "ga") {
    require_object(o, where, {"name", "tournament", "elites", "crossover_rate", "mutation_rate", "mutation_sigma",
                              "stall_generations", "max_evaluations", "polish", "polish_evaluations"});
    if (o.contains("tournament")) c.ga.tournament = static_cast<int>(integer(o["tournament"], key_path(where, "tournament"), 1));
    if (o.contains("elites")) c.ga.elites = static_cast<int>(integer(o["elites"], key_path(where, "elites"), 0));
    if (o.contains("crossover_rate")) c.ga.crossover_rate = fraction(o["crossover_rate"], key_path(where, "crossover_rate"));
    if (o.contains("mutation_rate")) c.ga.mutation_rate = fraction(o["mutation_rate"], key_path(where, "mutation_rate"));
    if (o.contains("mutation_sigma")) c.ga.mutation_sigma = fraction(o["mutation_sigma"], key_path(where, "mutation_sigma"));
    if (o.contains("stall_generations"))
      c.ga.stall_generations = static_cast<int>(integer(o["stall_generations"], key_path(where, "stall_generations"), 0));
    if (o.contains("max_evaluations")) c.ga.max_evaluations = integer(o["max_evaluations"], key_path(where, "max_evaluations"), 0);
  } else if (c.optimizer == "nlopt") {
    require_object(o, where, {"name", "algorithm", "polish", "polish_evaluations"});
    c.nlopt.algorithm = text(required(o, "algorithm", where), key_path(where, "algorithm"));
    if (c.nlopt.algorithm != "esch" && c.nlopt.algorithm != "crs2" && c.nlopt.algorithm != "isres")
      throw InputError(key_path(where, "algorithm") + ": unknown NLopt algorithm '" + c.nlopt.algorithm + "' (esch, crs2, isres)");
  } else {
    throw InputError(name_where + ": unknown optimizer '" + c.optimizer + "' (ga or nlopt)");
  }
  if (o.contains("polish")) {
    c.polish = text(o["polish"], key_path(where, "polish"));
    if (c.polish != "bobyqa" && c.polish != "sbplx")
      throw InputError(key_path(where, "polish") + ": unknown local optimizer '" + c.polish + "' (bobyqa or sbplx)");
  }
  if (o.contains("polish_evaluations")) c.polish_evaluations = integer(o["polish_evaluations"], key_path(where, "polish_evaluations"), 1);
}

}  // namespace

RunConfig parse_run_config(const Json& json, const std::string& where, const std::string& dir) {
  require_object(json, where, {"robot", "profile", "scenario", "fitness", "optimizer", "population", "generations",
                               "gene_bounds", "seed", "threads", "output", "checkpoint_every"});
  RunConfig c;
  c.source = json;
  if (json.contains("robot")) c.robot = relative_to(dir, text(json["robot"], key_path(where, "robot")));
  if (json.contains("profile")) c.profile = relative_to(dir, text(json["profile"], key_path(where, "profile")));
  const Json& scenario = required(json, "scenario", where);
  const std::string scenario_where = key_path(where, "scenario");
  if (scenario.is_string()) {
    const std::string path = relative_to(dir, scenario.get<std::string>());
    c.scenario = load_scenario(path);
    c.source["scenario"] = read_json_file(path);  // the run's record holds what it ran on
  } else {
    c.scenario = read_scenario(scenario, scenario_where);
  }
  c.fitness = fitness_kind(text(required(json, "fitness", where), key_path(where, "fitness")), key_path(where, "fitness"));
  if (json.contains("optimizer")) read_optimizer(json["optimizer"], key_path(where, "optimizer"), c);
  if (json.contains("population")) c.ga.population = static_cast<int>(integer(json["population"], key_path(where, "population"), 2));
  if (json.contains("generations")) c.ga.generations = static_cast<int>(integer(json["generations"], key_path(where, "generations"), 0));
  // NLopt gets the GA's budget: the first population, then the children of every generation.
  c.nlopt.evaluations = static_cast<long>(c.ga.population) +
                        static_cast<long>(c.ga.generations) * std::max(0, c.ga.population - c.ga.elites);
  if (json.contains("gene_bounds")) {
    const Vec2 b = interval(json["gene_bounds"], key_path(where, "gene_bounds"));
    c.gene_min = b[0];
    c.gene_max = b[1];
  }
  if (json.contains("seed")) c.seed = static_cast<std::uint64_t>(integer(json["seed"], key_path(where, "seed"), 0));
  if (json.contains("threads")) c.threads = static_cast<int>(integer(json["threads"], key_path(where, "threads"), 1));
  if (json.contains("output")) c.output = text(json["output"], key_path(where, "output"));
  if (json.contains("checkpoint_every"))
    c.checkpoint_every = static_cast<int>(integer(json["checkpoint_every"], key_path(where, "checkpoint_every"), 0));
  return c;
}

RunConfig read_run_config(const std::string& path) {
  return parse_run_config(read_json_file(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace jointly
