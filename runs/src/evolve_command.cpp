// `jointly evolve`: evolve the agents' gains on a scenario, with progress, checkpoints and the
// champion exported as alpha.json.
#include "cli_common.hpp"
#include "progress.hpp"

#include <jointly/core/error.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace jointly {
namespace {

namespace fs = std::filesystem;

struct EvolveCommand {
  std::string config_file;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::string out;
  bool resume = false;
  int pause_after = 0;
};

// What decides the result: the config less where it is written and how many threads run it.
Json result_config(const RunConfig& c) {
  Json j = c.source;
  j["seed"] = c.seed;
  j.erase("threads");
  j.erase("output");
  return j;
}

std::string fitness_detail(const GenerationRecord& r, double evals_per_second) {
  std::ostringstream s;
  s.precision(5);
  s << "gen " << r.generation << " best " << r.best << " mean " << r.mean << " (" << r.champion.reached << "/"
    << r.champion.episodes << " reached) | " << static_cast<long>(evals_per_second) << " eval/s";
  return s.str();
}

std::string history_csv(const std::vector<GenerationRecord>& history) {
  std::ostringstream s;
  s.precision(17);
  s << "generation,evaluations,best_fitness,mean_fitness,reached,episodes,time_s,distance_m,energy_J,smoothness,chatter,"
       "chatter_worst_joint\n";
  for (const GenerationRecord& r : history) {
    const MotionMetrics& m = r.champion.mean;
    s << r.generation << ',' << r.evaluations << ',' << r.best << ',' << r.mean << ',' << r.champion.reached << ','
      << r.champion.episodes << ',' << m.time << ',' << m.distance << ',' << m.energy << ',' << m.smoothness << ','
      << m.chatter << ',' << m.chatter_worst_joint << '\n';
  }
  return s.str();
}

Json alpha_json(const Robot& robot, const RunConfig& c, const GainProblem& problem, const Individual& champion) {
  const Evaluation& e = champion.evaluation;
  return {{"robot", robot.model.name},
          {"fitness", {{"name", fitness_name(c.fitness)}, {"value", e.fitness}, {"worst", e.worst},
                       {"episodes", e.episodes}, {"reached", e.reached}}},
          {"metrics", metrics_json(e.mean)},
          {"largest_metrics", metrics_json(e.largest)},
          {"fitness_by_kind", fitness_by_kind_json(e)},
          {"seed", c.seed},
          {"config", result_config(c)},
          {"gains", gains_json(robot, problem.gains(champion.genes))}};
}

class GaRun {
 public:
  GaRun(const RunConfig& c, const GainProblem& problem, fs::path dir) : c_(c), problem_(problem), dir_(std::move(dir)) {}

  // Runs (or continues) the GA; false when paused before the end.
  bool run(bool resume, int pause_after, const Genes& start) {
    const fs::path checkpoint = dir_ / "checkpoint.json";
    std::error_code ec;
    if (resume && fs::exists(fs::symlink_status(checkpoint, ec))) {
      state_ = load(checkpoint.string());
    } else {
      if (resume) std::cerr << "jointly: no checkpoint in " << dir_.string() << ", starting afresh\n";
      state_ = ga_start(problem_, c_.ga, c_.seed, {start}, c_.threads);
    }
    ProgressBar bar(c_.ga.generations);
    const long evaluations_before = state_.evaluations;
    int this_time = 0;
    bar.update(state_.generation, fitness_detail(state_.history.back(), 0));
    while (!ga_finished(state_, c_.ga)) {
      if (pause_after > 0 && this_time == pause_after) {
        save(checkpoint.string());
        bar.finish();
        return false;
      }
      ga_generation(problem_, c_.ga, state_, c_.threads);
      ++this_time;
      bar.update(state_.generation, fitness_detail(state_.history.back(), bar.rate(state_.evaluations - evaluations_before)));
      if (c_.checkpoint_every > 0 && state_.generation % c_.checkpoint_every == 0) save(checkpoint.string());
    }
    bar.finish();
    save(checkpoint.string());
    return true;
  }

  const GaState& state() const { return state_; }

 private:
  void save(const std::string& path) const { write_json_atomically(path, ga_checkpoint_json(state_, result_config(c_))); }

  GaState load(const std::string& path) const {
    return read_ga_checkpoint(read_json_file(path), path, result_config(c_), c_.ga, problem_);
  }

  const RunConfig& c_;
  const GainProblem& problem_;
  fs::path dir_;
  GaState state_;
};

// A history row every `population` evaluations, so that NLopt's runs plot beside the GA's.
Individual run_nlopt(const RunConfig& c, const GainProblem& problem, const Genes& start, std::vector<GenerationRecord>& history) {
  ProgressBar bar(c.nlopt.evaluations);
  auto progress = [&](long evaluations, const Individual& best) {
    if (evaluations % c.ga.population != 0 && evaluations != c.nlopt.evaluations) return;
    const double fitness = best.evaluation.fitness;
    history.push_back({static_cast<int>(history.size()), evaluations, fitness, fitness, best.evaluation});
    std::ostringstream s;
    s << "eval " << evaluations << " best " << fitness << " | " << static_cast<long>(bar.rate(evaluations))
      << " eval/s";
    bar.update(evaluations, s.str());
  };
  Individual champion = nlopt_minimize(problem, c.nlopt, c.seed, start, progress);
  bar.finish();
  return champion;
}

// The local polish, as one more history row with the evaluations it really made.
Individual polish(const RunConfig& c, const GainProblem& problem, const Individual& champion,
                  std::vector<GenerationRecord>& history) {
  long used = 0;
  Individual polished = nlopt_polish(problem, champion, c.polish, c.polish_evaluations,
                                     [&used](long evaluations, const Individual&) { used = evaluations; });
  GenerationRecord r = history.back();
  r.generation += 1;
  r.evaluations += used;
  r.best = r.mean = polished.evaluation.fitness;
  r.champion = polished.evaluation;
  history.push_back(r);
  return polished;
}

void run(EvolveCommand cmd) {
  RunConfig c = read_run_config(cmd.config_file);
  if (cmd.seed) c.seed = *cmd.seed;
  if (cmd.threads) c.threads = *cmd.threads;
  if (!cmd.out.empty()) c.output = cmd.out;
  if (cmd.pause_after > 0 && c.optimizer != "ga") throw InputError("--pause-after: only the GA can be paused and resumed");
  const Robot robot = load_robot(c.robot, c.profile.empty() ? std::nullopt : std::optional(c.profile));
  const Evaluator evaluator(robot, c.scenario, c.fitness);
  const GainProblem problem(evaluator, c.gene_min, c.gene_max);
  const fs::path dir(c.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(c.output + ": cannot create the output directory");
  check_writable_directory(c.output);  // before the first evaluation, not at the first checkpoint

  const Genes start = problem.genes(robot.default_gains);
  std::vector<GenerationRecord> history;
  Individual champion;
  if (c.optimizer == "ga") {
    GaRun ga(c, problem, dir);
    if (!ga.run(cmd.resume, cmd.pause_after, start)) {
      std::cerr << "paused at generation " << ga.state().generation << "; continue with --resume\n";
      return;
    }
    champion = ga.state().population.front();
    history = ga.state().history;
  } else {
    champion = run_nlopt(c, problem, start, history);
  }
  if (!c.polish.empty()) champion = polish(c, problem, champion, history);
  const std::string alpha_path = (dir / "alpha.json").string();
  write_files_atomically({{(dir / "history.csv").string(), history_csv(history)},
                          {alpha_path, json_output_text(alpha_json(robot, c, problem, champion), alpha_path)}});
  std::cout << "champion " << fitness_name(c.fitness) << " fitness " << champion.evaluation.fitness << " ("
            << champion.evaluation.reached << "/" << champion.evaluation.episodes << " episodes reached); wrote "
            << (dir / "alpha.json").string() << " and history.csv\n";
}

}  // namespace

void add_evolve_command(CLI::App& app) {
  auto options = std::make_shared<EvolveCommand>();
  CLI::App* cmd = app.add_subcommand("evolve", "Evolve the agents' gains on a scenario (GA or NLopt)");
  cmd->add_option("--config", options->config_file, "run config (JSON); presets in runs/configs/")->required();
  cmd->add_option("--seed", options->seed, "override the config's seed")->check(integer_from(0, kMaxSeed));
  cmd->add_option("--threads", options->threads, "evaluation threads (the result does not depend on it)")
      ->check(integer_from(1, kMaxThreads));
  cmd->add_option("--out", options->out, "output directory (default: the config's)");
  cmd->add_flag("--resume", options->resume, "continue from the output directory's checkpoint");
  cmd->add_option("--pause-after", options->pause_after, "stop after N generations, leaving a checkpoint to --resume")
      ->check(integer_from(1, kMaxGenerations));
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
