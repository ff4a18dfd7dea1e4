#include <jointly/runs/run_config.hpp>

#include <jointly/core/error.hpp>

#include <algorithm>
#include <filesystem>

namespace jointly {
namespace {

// object[key] into `field` when the key is there, as a number within [0, 1].
void read_fraction(const Json& object, std::string_view key, const std::string& where, double& field) {
  const auto it = object.find(key);
  if (it == object.end()) return;
  field = number_within(*it, key_path(where, key), 0, 1);
}

// A robot file relative to the config's folder; "hrp2" is the built-in robot, not a file.
std::string robot_relative_to(const std::string& dir, const std::string& robot) {
  return robot == "hrp2" ? robot : relative_to(dir, robot);
}

}  // namespace

void read_optimizer(const Json& o, const std::string& where, RunConfig& c) {
  const std::string name_where = key_path(where, "name");
  c.optimizer = text(required(o, "name", where), name_where);
  if (c.optimizer == "ga") {
    require_object(o, where, {"name", "tournament", "elites", "crossover_rate", "mutation_rate", "mutation_sigma",
                              "stall_generations", "max_evaluations", "polish", "polish_evaluations"});
    read_integer(o, "tournament", where, 1, kMaxTournament, c.ga.tournament);
    read_integer(o, "elites", where, 0, kMaxPopulation, c.ga.elites);
    read_fraction(o, "crossover_rate", where, c.ga.crossover_rate);
    read_fraction(o, "mutation_rate", where, c.ga.mutation_rate);
    read_fraction(o, "mutation_sigma", where, c.ga.mutation_sigma);
    read_integer(o, "stall_generations", where, 0, kMaxGenerations, c.ga.stall_generations);
    read_integer(o, "max_evaluations", where, 0, kMaxEvaluations, c.ga.max_evaluations);
  } else if (c.optimizer == "nlopt") {
    require_object(o, where, {"name", "algorithm", "polish", "polish_evaluations"});
    c.nlopt.algorithm = text(required(o, "algorithm", where), key_path(where, "algorithm"));
    if (c.nlopt.algorithm != "esch" && c.nlopt.algorithm != "crs2" && c.nlopt.algorithm != "isres")
      throw InputError(key_path(where, "algorithm") + ": unknown NLopt algorithm '" + c.nlopt.algorithm + "' (esch, crs2, isres)");
  } else if (c.optimizer == "pagmo") {
    require_object(o, where, {"name", "algorithm", "polish", "polish_evaluations"});
    const std::string algorithm_where = key_path(where, "algorithm");
    c.pagmo.algorithm = text(required(o, "algorithm", where), algorithm_where);
    const auto& names = pagmo_algorithms();
    if (c.pagmo.algorithm != "nsga2" && std::find(names.begin(), names.end(), c.pagmo.algorithm) == names.end())
      throw InputError(algorithm_where + ": unknown pagmo algorithm '" + c.pagmo.algorithm + "' (" + pagmo_algorithm_list() +
                       "; nsga2 with several objectives)");
  } else {
    throw InputError(name_where + ": unknown optimizer '" + c.optimizer + "' (ga, nlopt or pagmo)");
  }
  if (o.contains("polish")) {
    c.polish = text(o["polish"], key_path(where, "polish"));
    if (c.polish != "bobyqa" && c.polish != "sbplx")
      throw InputError(key_path(where, "polish") + ": unknown local optimizer '" + c.polish + "' (bobyqa or sbplx)");
  }
  read_integer(o, "polish_evaluations", where, 1, kMaxEvaluations, c.polish_evaluations);
}

namespace {

void read_chatter_bounds(const Json& b, const std::string& where, ChatterBounds& bounds) {
  require_object(b, where, {"mean", "worst_joint"});
  if (b.contains("mean")) bounds.mean = number_within(b["mean"], key_path(where, "mean"), kMinChatterBound, kMaxChatterBound);
  if (b.contains("worst_joint"))
    bounds.worst_joint = number_within(b["worst_joint"], key_path(where, "worst_joint"), kMinChatterBound, kMaxChatterBound);
}

void read_migration(const Json& m, const std::string& where, MigrationSettings& migration) {
  require_object(m, where, {"every", "count", "topology"});
  read_integer(m, "every", where, 0, kMaxGenerations, migration.every);
  read_integer(m, "count", where, 0, kMaxPopulation, migration.count);
  if (!m.contains("topology")) return;
  const std::string name = text(m["topology"], key_path(where, "topology"));
  const std::optional<Topology> topology = topology_named(name);
  if (!topology) throw InputError(key_path(where, "topology") + ": unknown topology '" + name + "' (ring or full)");
  migration.topology = *topology;
}

// "fitness": one kind, or a list of two or three (several objectives: pagmo's nsga2).
void read_fitness(const Json& fitness, const std::string& where, RunConfig& c) {
  if (!fitness.is_array()) {
    c.fitness = fitness_kind(text(fitness, where), where);
    return;
  }
  if (fitness.size() < 2 || fitness.size() > 3)
    throw InputError(where + ": expected one fitness kind or a list of two or three, got " + shown(fitness));
  for (std::size_t k = 0; k < fitness.size(); ++k) {
    const std::string item = where + "[" + std::to_string(k) + "]";
    const FitnessKind kind = fitness_kind(text(fitness[k], item), item);
    if (std::find(c.objectives.begin(), c.objectives.end(), kind) != c.objectives.end())
      throw InputError(item + ": '" + std::string(fitness_name(kind)) + "' is listed twice");
    c.objectives.push_back(kind);
  }
  c.fitness = c.objectives.front();
}

// Several objectives are pagmo's nsga2, whether the optimizer says so or is left out.
void choose_nsga2(const Json& json, const std::string& where, RunConfig& c) {
  if (c.objectives.empty()) return;
  if (json.contains("optimizer") && c.optimizer != "pagmo")
    throw InputError(key_path(where, "optimizer.name") + ": several objectives (\"fitness\": [...]) need pagmo's nsga2, not " +
                     c.optimizer);
  if (!c.polish.empty()) throw InputError(key_path(where, "optimizer.polish") + ": a Pareto front has no one champion to polish");
  if (!json.contains("optimizer")) {
    c.optimizer = "pagmo";
    c.pagmo.algorithm = "nsga2";
  }
}

}  // namespace

RunConfig parse_run_config(const Json& json, const std::string& where, const std::string& dir) {
  require_object(json, where, {"robot", "profile", "scenario", "fitness", "optimizer", "population", "generations",
                               "gene_bounds", "seed", "threads", "output", "checkpoint_every", "heldout_every",
                               "migration", "chatter_bounds", "support_leg", "turn_demand", "braking", "self_collision"});
  RunConfig c;
  c.source = json;
  if (json.contains("robot")) c.robot = robot_relative_to(dir, text(json["robot"], key_path(where, "robot")));
  if (json.contains("profile")) c.profile = relative_to(dir, text(json["profile"], key_path(where, "profile")));
  const Json& scenario = required(json, "scenario", where);
  const std::string scenario_where = key_path(where, "scenario");
  if (scenario.is_string()) {
    const std::string path = relative_to(dir, scenario.get<std::string>());
    c.scenario = load_scenario(path);
    c.source["scenario"] = read_json_file(path);  // the run's record holds what it ran on
    c.inputs.push_back(path);
  } else {
    c.scenario = read_scenario(scenario, scenario_where);
    if (!c.scenario.heldout.empty()) c.scenario.heldout = relative_to(dir, c.scenario.heldout);
  }
  for (const std::string& file : {c.robot == "hrp2" ? std::string() : c.robot, c.profile, c.scenario.heldout})
    if (!file.empty()) c.inputs.push_back(file);
  const std::string fitness_where = key_path(where, "fitness");
  read_fitness(required(json, "fitness", where), fitness_where, c);
  const bool speed_error = c.fitness == FitnessKind::speed_error ||
                           std::find(c.objectives.begin(), c.objectives.end(), FitnessKind::speed_error) != c.objectives.end();
  if (speed_error && c.scenario.speed.shape == SpeedProfile::Shape::none)
    throw InputError(fitness_where + ": speed_error needs a scenario with a \"speed\" profile");
  if (json.contains("optimizer")) read_optimizer(json["optimizer"], key_path(where, "optimizer"), c);
  choose_nsga2(json, where, c);
  read_integer(json, "population", where, 2, kMaxPopulation, c.ga.population);
  read_integer(json, "generations", where, 0, kMaxGenerations, c.ga.generations);
  if (json.contains("chatter_bounds")) read_chatter_bounds(json["chatter_bounds"], key_path(where, "chatter_bounds"), c.chatter_bounds);
  if (json.contains("migration")) read_migration(json["migration"], key_path(where, "migration"), c.migration);
  if (json.contains("support_leg")) c.carriers_wait_for_stall = support_leg_waits(json["support_leg"], key_path(where, "support_leg"));
  if (json.contains("turn_demand"))
    c.turn_demand = number_within(json["turn_demand"], key_path(where, "turn_demand"), 0, kMaxTurnDemand);
  if (json.contains("braking")) c.brakes_for_target = agents_brake(json["braking"], key_path(where, "braking"));
  if (json.contains("self_collision")) c.self_collision = either(json["self_collision"], key_path(where, "self_collision"), "on", "off");
  if (c.migration.count > c.ga.population)
    throw InputError(key_path(where, "migration.count") + ": " + std::to_string(c.migration.count) +
                     " migrants from a population of " + std::to_string(c.ga.population));
  if (c.ga.elites > c.ga.population)
    throw InputError(key_path(where, "optimizer.elites") + ": " + std::to_string(c.ga.elites) +
                     " elites in a population of " + std::to_string(c.ga.population));
  // NLopt gets the GA's budget: the first population, then the children of every generation.
  c.nlopt.evaluations = static_cast<long>(c.ga.population) +
                        static_cast<long>(c.ga.generations) * std::max(0, c.ga.population - c.ga.elites);
  c.pagmo.population = c.ga.population;
  c.pagmo.evaluations = c.nlopt.evaluations;
  // The gain problem's dimension waits for the robot; pagmo's population rules do not depend on it.
  if (c.optimizer == "pagmo") {
    check_pagmo_settings(c.pagmo, 2, std::max<std::size_t>(1, c.objectives.size()), where);
    if (c.scenario.sample.targets > 0 && c.scenario.sample.per_generation)
      throw InputError(key_path(where, "scenario.sample.resample") + ": pagmo's algorithms keep their population's fitness "
                       "from one generation to the next; episodes drawn anew every generation need the GA (or \"never\")");
  }
  if (json.contains("gene_bounds")) {
    const Vec2 b = interval(json["gene_bounds"], key_path(where, "gene_bounds"), kMinLog10Gain, kMaxLog10Gain);
    c.gene_min = b[0];
    c.gene_max = b[1];
  }
  read_integer(json, "seed", where, 0, kMaxSeed, c.seed);
  read_integer(json, "threads", where, 1, kMaxThreads, c.threads);
  if (json.contains("output")) c.output = text(json["output"], key_path(where, "output"));
  read_integer(json, "checkpoint_every", where, 0, kMaxGenerations, c.checkpoint_every);
  read_integer(json, "heldout_every", where, 0, kMaxGenerations, c.heldout_every);
  return c;
}

std::unique_ptr<Optimizer> polished(const RunConfig& c, std::unique_ptr<Optimizer> optimizer) {
  if (c.polish.empty()) return optimizer;
  return std::make_unique<Polished>(std::move(optimizer), c.polish, c.polish_evaluations);
}

std::unique_ptr<Optimizer> make_optimizer(const RunConfig& c, Problem problem, const Genes& start) {
  if (c.optimizer == "ga") return polished(c, std::make_unique<Ga>(std::move(problem), c.ga, c.seed, std::vector<Genes>{start}));
  if (c.optimizer == "pagmo")
    return polished(c, std::make_unique<PagmoOptimizer>(std::move(problem), c.pagmo, c.seed, start, c.objectives));
  return polished(c, std::make_unique<NloptOptimizer>(std::move(problem), c.nlopt, c.seed, start, c.ga.population));
}

std::unique_ptr<Island> make_island(const RunConfig& c, Problem problem, const Genes& start, const IslandNetwork& network) {
  if (c.optimizer != "ga") throw InputError("--islands: only the GA has a population to migrate (the config's optimizer is " + c.optimizer + ")");
  Ga ga(std::move(problem), c.ga, island_seed(c.seed, network.rank()), {start});
  return std::make_unique<Island>(std::move(ga), network, c.migration);
}

RunConfig read_run_config(const std::string& path) {
  RunConfig c = parse_run_config(read_json_file(path), path, std::filesystem::path(path).parent_path().string());
  c.inputs.push_back(path);
  return c;
}

Robot load_robot(const RunConfig& c) {
  Robot robot = load_robot(c.robot, c.profile.empty() ? std::nullopt : std::optional(c.profile));
  if (c.carriers_wait_for_stall) robot.carriers_wait_for_stall = *c.carriers_wait_for_stall;
  if (c.turn_demand) robot.turn_demand = *c.turn_demand;
  if (c.brakes_for_target) robot.brakes_for_target = *c.brakes_for_target;
  robot.self_collision = c.self_collision;
  return robot;
}

}  // namespace jointly
