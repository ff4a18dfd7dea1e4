// Run configs (JSON, validated: an unknown key, a wrong type or a value out of its range is an
// InputError naming the key; see robots/json_input.hpp for the limits every JSON file obeys).
//
// {
//   "robot": "hrp2" | "path/to/robot.urdf",      relative paths are relative to the config file;
//                                                default: the profile's "urdf", else hrp2
//   "profile": "path/to/profile.json",          optional
//   "scenario": "path/to/scenario.json" | {...}, see fitness/scenario.hpp
//   "fitness": "time" | "distance" | "energy" | "deviation" | "chatter" | "speed_error",
//              (speed_error: the scenario needs a "speed")
//            | ["time", "energy"],           two or three kinds, each once: several objectives,
//                                            pagmo's nsga2 (the optimizer may be omitted or name it),
//                                            and the result is a Pareto front (front.json)
//   "optimizer": {"name": "ga", "tournament": 3, "elites": 2, "crossover_rate": 0.9,
//                 "mutation_rate": 0.3, "mutation_sigma": 0.07, "stall_generations": 0,
//                 "max_evaluations": 0}
//              | {"name": "nlopt", "algorithm": "esch" | "crs2" | "isres"}
//              | {"name": "pagmo", "algorithm": "sga" | "de" | "sade" | "pso" | "pso_gen" | "cmaes" |
//                                               "xnes" | "nsga2"},
//                 (nsga2 only with several objectives)
//                 plus for either: "polish": "bobyqa" | "sbplx", "polish_evaluations": N
//   "population": 24, "generations": 30,          NLopt and pagmo get the GA's budget of evaluations:
//                                                 population + generations x (population - elites)
//   "gene_bounds": [-4, 0],                       log10 of the smallest and largest gain
//   "seed": 1, "threads": 2,
//   "output": "out/energy",                       relative to the working directory
//   "checkpoint_every": 5,                        generations (GA only: NLopt's and pagmo's state
//                                                 cannot be written); 0: never
//   "heldout_every": 5,                           generations: the champion's held-out fitness in
//                                                 history.csv, when the scenario samples or names a
//                                                 "heldout" file (fitness/scenario.hpp); 0: never
//   "migration": {"every": 5, "count": 2,         for `evolve --islands` (MPI): every `every`
//                 "topology": "ring" | "full"}    generations each island sends its `count` best
//   "chatter_bounds": {"mean": 0.5,               reversals per joint per second: a reached episode
//                      "worst_joint": 3}          beyond either scores between the reached ones
//                                                 within them and the misses (fitness.hpp); each
//                                                 optional, none by default
//   "support_leg": "always" | "on-stall"          whether the support leg pulls on the target from
//                                                 the start (the paper) or keeps the balance only
//                                                 until the hand stalls
//                                                 (Controller::carriers_wait_for_stall); default:
//                                                 the robot profile's
//   "turn_demand": 0.05                           rad, 0 to 1: how much a joint must be asked to
//                                                 step against its last motion before it turns
//                                                 back (Controller::turn_demand); 0: at once, as
//                                                 in the paper; default: the robot profile's
//   "braking": "on" | "off"                       whether every joint brakes for the target, no
//                                                 faster on its way than it could stop at its
//                                                 acceleration limit, or speeds on until its
//                                                 gradient turns, as in the paper
//                                                 (Controller::brakes_for_target); default: the
//                                                 robot profile's
//   "self_collision": "on" | "off"                keep the robot's bodies clear of each other in
//                                                 every episode, as `reach` does by default
//                                                 (ClearanceOptions::self_collision); default off
// }
//
// Ranges (integers are read at full width, never narrowed):
//   population 2 to 10000; elites 0 to population; tournament 1 to 1000;
//   generations, stall_generations, checkpoint_every, heldout_every 0 to 100000;
//   max_evaluations 0 to 10^12, polish_evaluations 1 to 10^12;
//   migration.every 0 (never) to 100000, migration.count 0 to population;
//   chatter_bounds.mean and .worst_joint 1e-3 to 1e3;
//   crossover_rate, mutation_rate, mutation_sigma 0 to 1; gene_bounds within [-12, 3] (gains up
//   to kMaxGain); seed 0 to 2^63 - 1; threads 1 to 256.
#pragma once

#include <jointly/evolve/ga.hpp>
#include <jointly/evolve/islands.hpp>
#include <jointly/evolve/nlopt_optimizer.hpp>
#include <jointly/evolve/pagmo_optimizer.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/robots/json_input.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

namespace jointly {

constexpr long long kMaxPopulation = 10000;
constexpr long long kMaxTournament = 1000;
constexpr long long kMaxGenerations = 100000;
constexpr long long kMaxEvaluations = 1000000000000;
constexpr double kMinLog10Gain = -12, kMaxLog10Gain = 3;  // 10^3 = kMaxGain
constexpr long long kMaxSeed = std::numeric_limits<long long>::max();
constexpr long long kMaxThreads = 256;
constexpr double kMinChatterBound = 1e-3, kMaxChatterBound = 1e3;  // reversals per joint per second

struct RunConfig {
  std::string robot;  // empty: the profile's "urdf", else hrp2
  std::string profile;
  Scenario scenario;
  FitnessKind fitness = FitnessKind::energy;  // with several objectives, the first
  std::vector<FitnessKind> objectives;        // several objectives; empty: one, `fitness`
  std::string optimizer = "ga";  // "ga", "nlopt" or "pagmo"
  GaSettings ga;
  NloptSettings nlopt;
  PagmoSettings pagmo;
  std::string polish;  // empty: none
  long polish_evaluations = 200;
  double gene_min = -4, gene_max = 0;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string output = "out/run";
  int checkpoint_every = 5;
  MigrationSettings migration;
  int heldout_every = 5;
  ChatterBounds chatter_bounds;  // none unless the config sets them
  std::optional<bool> carriers_wait_for_stall;  // "support_leg"; none: the robot profile's
  std::optional<double> turn_demand;            // rad; none: the robot profile's
  std::optional<bool> brakes_for_target;        // "braking"; none: the robot profile's
  bool self_collision = false;                  // Robot::self_collision of every episode
  Json source;  // the config as read (scenario inlined), kept in alpha.json
  std::vector<std::string> inputs;  // the files it was read from: no output of its run may be one
};

RunConfig read_run_config(const std::string& path);
// The config's robot ("robot", "profile"), with its support leg, turn demand and braking as
// "support_leg", "turn_demand" and "braking" say if they do, and self-collision as
// "self_collision" says.
Robot load_robot(const RunConfig& c);
// An "optimizer" object (the schema above) into `c`: optimizer, ga, nlopt, pagmo, polish and
// polish_evaluations; `where` names the object in messages.
void read_optimizer(const Json& optimizer, const std::string& where, RunConfig& c);
// Parses a config held in memory; `dir` is where relative paths start.
RunConfig parse_run_config(const Json& json, const std::string& where, const std::string& dir);

// The config's optimiser on `problem`, from `start` (the default gains' genes: the GA's first
// population holds them, NLopt starts there), wrapped in its polish if it names one.
std::unique_ptr<Optimizer> make_optimizer(const RunConfig& c, Problem problem, const Genes& start);
// Island `network.rank()` of an island-model run: the config's GA (only a GA has a population to
// migrate), seeded with island_seed(seed, rank), migrating as the config's `migration` says. Not
// polished: polished() wraps it.
std::unique_ptr<Island> make_island(const RunConfig& c, Problem problem, const Genes& start, const IslandNetwork& network);
// `optimizer` wrapped in the config's polish, if it names one.
std::unique_ptr<Optimizer> polished(const RunConfig& c, std::unique_ptr<Optimizer> optimizer);

}  // namespace jointly
