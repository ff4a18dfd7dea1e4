// Run configs, through read_run_config() as `jointly evolve --config C.json` reads them. The
// config sits beside a copy of runs/configs/scenarios/, so that the presets' relative scenario
// paths resolve as they do in the source tree.
#include "scenario_check.hpp"

#include <jointly/runs/run_config.hpp>

#include <filesystem>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::filesystem::copy(JOINTLY_FUZZ_SCENARIOS, jointly::fuzz::temp_dir() + "/scenarios",
                        std::filesystem::copy_options::recursive);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jointly;
  const std::string path = fuzz::write_file("config.json", data, size);
  RunConfig c;
  if (!fuzz::accepted([&] { c = read_run_config(path); })) return 0;
  fuzz::check_scenario(c.scenario);
  fuzz::require(c.optimizer == "ga" || c.optimizer == "nlopt", "optimizer is ga or nlopt");
  // The minimums the parser checks: a value below one here was narrowed after the check.
  fuzz::require(c.ga.population >= 2, "population is at least 2");
  fuzz::require(c.ga.generations >= 0, "generations is not negative");
  fuzz::require(c.ga.tournament >= 1, "tournament is at least 1");
  fuzz::require(c.ga.elites >= 0, "elites is not negative");
  fuzz::require(c.ga.stall_generations >= 0, "stall_generations is not negative");
  fuzz::require(c.ga.max_evaluations >= 0, "max_evaluations is not negative");
  fuzz::require(c.threads >= 1, "threads is at least 1");
  fuzz::require(c.checkpoint_every >= 0, "checkpoint_every is not negative");
  fuzz::require(c.polish_evaluations >= 1, "polish_evaluations is at least 1");
  fuzz::require(c.nlopt.evaluations >= c.ga.population, "NLopt's budget covers a population");
  const Json& j = c.source;
  fuzz::require_read_as_written(j, "population", c.ga.population, "population");
  fuzz::require_read_as_written(j, "generations", c.ga.generations, "generations");
  fuzz::require_read_as_written(j, "seed", c.seed, "seed");
  fuzz::require_read_as_written(j, "threads", c.threads, "threads");
  fuzz::require_read_as_written(j, "checkpoint_every", c.checkpoint_every, "checkpoint_every");
  if (const auto o = j.find("optimizer"); o != j.end() && o->is_object()) {
    fuzz::require_read_as_written(*o, "tournament", c.ga.tournament, "tournament");
    fuzz::require_read_as_written(*o, "elites", c.ga.elites, "elites");
    fuzz::require_read_as_written(*o, "stall_generations", c.ga.stall_generations, "stall_generations");
    fuzz::require_read_as_written(*o, "max_evaluations", c.ga.max_evaluations, "max_evaluations");
    fuzz::require_read_as_written(*o, "polish_evaluations", c.polish_evaluations, "polish_evaluations");
  }
  if (const auto s = j.find("scenario"); s != j.end() && s->is_object())
    fuzz::require_read_as_written(*s, "max_cycles", c.scenario.episode.max_cycles, "scenario max_cycles");
  for (auto [name, fraction] : {std::pair{"crossover_rate", c.ga.crossover_rate},
                                std::pair{"mutation_rate", c.ga.mutation_rate},
                                std::pair{"mutation_sigma", c.ga.mutation_sigma}})
    fuzz::require(fraction >= 0 && fraction <= 1, std::string(name) + " is within [0, 1]");
  fuzz::require_finite(c.gene_min, "gene_bounds[0]");
  fuzz::require_finite(c.gene_max, "gene_bounds[1]");
  fuzz::require(c.gene_min < c.gene_max, "gene bounds are ordered");
  return 0;
}
