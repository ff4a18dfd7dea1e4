// Run configs (JSON, validated: an unknown key or a wrong type is an InputError naming the key).
//
// {
//   "robot": "hrp2" | "path/to/robot.urdf",      relative paths are relative to the config file
//   "profile": "path/to/profile.json",          optional
//   "scenario": "path/to/scenario.json" | {...}, see fitness/scenario.hpp
//   "fitness": "time" | "distance" | "energy",
//   "optimizer": {"name": "ga", "tournament": 3, "elites": 2, "crossover_rate": 0.9,
//                 "mutation_rate": 0.3, "mutation_sigma": 0.07, "stall_generations": 0,
//                 "max_evaluations": 0}
//              | {"name": "nlopt", "algorithm": "esch" | "crs2" | "isres"},
//                 plus for either: "polish": "bobyqa" | "sbplx", "polish_evaluations": N
//   "population": 24, "generations": 30,          NLopt gets the GA's budget of evaluations:
//                                                 population + generations x (population - elites)
//   "gene_bounds": [-4, 0],                       log10 of the smallest and largest gain
//   "seed": 1, "threads": 2,
//   "output": "out/energy",                       relative to the working directory
//   "checkpoint_every": 5                         generations (GA only); 0: never
// }
#pragma once

#include <jointly/evolve/ga.hpp>
#include <jointly/evolve/nlopt_optimizer.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/robots/json_input.hpp>

#include <cstdint>
#include <string>

namespace jointly {

struct RunConfig {
  std::string robot = "hrp2";
  std::string profile;
  Scenario scenario;
  FitnessKind fitness = FitnessKind::energy;
  std::string optimizer = "ga";  // "ga" or "nlopt"
  GaSettings ga;
  NloptSettings nlopt;
  std::string polish;  // empty: none
  long polish_evaluations = 200;
  double gene_min = -4, gene_max = 0;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string output = "out/run";
  int checkpoint_every = 5;
  Json source;  // the config as read (scenario inlined), kept in alpha.json
};

RunConfig read_run_config(const std::string& path);
// Parses a config held in memory; `dir` is where relative paths start.
RunConfig parse_run_config(const Json& json, const std::string& where, const std::string& dir);

}  // namespace jointly
