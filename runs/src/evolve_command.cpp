// `jointly evolve`: evolve the agents' gains on a scenario, with progress, checkpoints and the
// champion exported as alpha.json (the run itself is evolution.hpp's).
#include "cli_common.hpp"
#include "evolution.hpp"
#include "progress.hpp"

#include <jointly/core/error.hpp>
#include <jointly/runs/commands.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace jointly {
namespace {

struct EvolveCommand {
  std::string config_file;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::string out;
  bool resume = false;
  int pause_after = 0;
  bool islands = false;
};

std::string fitness_detail(const GenerationRecord& r, double evals_per_second) {
  std::ostringstream s;
  s.precision(5);
  s << "gen " << r.generation << " best " << r.best << " mean " << r.mean << " (" << r.champion.reached << "/"
    << r.champion.episodes << " reached) | " << static_cast<long>(evals_per_second) << " eval/s";
  return s.str();
}

void run(EvolveCommand cmd) {
  RunConfig c = read_run_config(cmd.config_file);
  if (cmd.seed) c.seed = *cmd.seed;
  if (cmd.threads) c.threads = *cmd.threads;
  if (!cmd.out.empty()) c.output = cmd.out;
  if (cmd.pause_after > 0 && c.optimizer != "ga") throw InputError("--pause-after: only the GA can be paused and resumed");
  if (cmd.islands && !IslandNetwork::compiled_in())
    throw InputError("--islands: this jointly was built without MPI (scripts/setup installs libopenmpi-dev; rebuild)");
  const Robot robot = load_robot(c);
  std::optional<IslandNetwork> network;
  if (cmd.islands) network.emplace();
  Evolution evolution(robot, c, network ? &*network : nullptr);
  ProgressBar bar(evolution.budget());
  const EvolutionEnd end = evolution.run(cmd.resume, cmd.pause_after, [&](const GenerationRecord& r, long at_start) {
    bar.update(r.evaluations, fitness_detail(r, bar.rate(r.evaluations - at_start)));
  });
  if (!end.leader) return;
  bar.finish();
  if (end.paused) {
    std::cerr << "paused at generation " << end.generation << "; continue with --resume\n";
    return;
  }
  std::cout << "champion " << fitness_name(c.fitness) << " fitness " << end.champion.fitness << " (" << end.champion.reached
            << "/" << end.champion.episodes << " episodes reached"
            << (end.island ? ", island " + std::to_string(*end.island) : std::string()) << "); wrote " << end.alpha_path
            << (end.island ? ", history.csv and islands.csv\n" : c.objectives.empty() ? " and history.csv\n" : ", history.csv, front.json and front.csv\n");
}

}  // namespace

void add_evolve_command(CLI::App& app) {
  auto options = std::make_shared<EvolveCommand>();
  CLI::App* cmd = app.add_subcommand("evolve", "Evolve the agents' gains on a scenario (GA, NLopt or pagmo; a Pareto front with several objectives)");
  cmd->add_option("--config", options->config_file, "run config (JSON); presets in runs/configs/")->required();
  cmd->add_option("--seed", options->seed, "override the config's seed")->check(integer_from(0, kMaxSeed));
  cmd->add_option("--threads", options->threads, "evaluation threads (the result does not depend on it)")
      ->check(integer_from(1, kMaxThreads));
  cmd->add_option("--out", options->out, "output directory (default: the config's)");
  cmd->add_flag("--resume", options->resume, "continue from the output directory's checkpoint");
  cmd->add_option("--pause-after", options->pause_after, "stop after N generations, leaving a checkpoint to --resume")
      ->check(integer_from(1, kMaxGenerations));
  cmd->add_flag("--islands", options->islands,
                "one island per MPI rank (run under mpirun), migrating as the config's \"migration\" says");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
