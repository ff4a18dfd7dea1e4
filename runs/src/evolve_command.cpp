// `jointly evolve`: evolve the agents' gains on a scenario, with progress, checkpoints and the
// champion exported as alpha.json.
#include "cli_common.hpp"
#include "progress.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/checkpoint.hpp>
#include <jointly/evolve/gain_problem.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <filesystem>
#include <iostream>
#include <map>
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

// The champion's held-out fitness by generation, every heldout_every generations. A checkpoint
// keeps it (its "run" part), so that a resumed run writes the history an uninterrupted one does.
using HeldoutCurve = std::map<int, double>;

Json curve_json(const HeldoutCurve& curve) {
  Json j = Json::array();
  for (const auto& [generation, fitness] : curve) j.push_back({generation, fitness});
  return j;
}

HeldoutCurve curve_from_json(const Json& run, const std::string& where) {
  HeldoutCurve curve;
  if (run.is_null()) return curve;
  require_object(run, where, {"heldout_curve"});
  const std::string at = key_path(where, "heldout_curve");
  const Json& points = array(required(run, "heldout_curve", where), at, "[generation, fitness] pairs");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string point = at + "[" + std::to_string(k) + "]";
    const Json& p = array(points[k], point, "[generation, fitness]");
    if (p.size() != 2) throw InputError(point + ": expected [generation, fitness], got " + shown(p));
    curve[static_cast<int>(integer_within(p[0], point + "[0]", 0, kMaxGenerations))] = finite_number(p[1], point + "[1]");
  }
  return curve;
}

// One row per generation; with a held-out judge, its fitness where the curve has one.
std::string history_csv(const std::vector<GenerationRecord>& history, const HeldoutCurve* curve) {
  std::ostringstream s;
  s.precision(17);
  s << "generation,evaluations,best_fitness,mean_fitness,reached,episodes,time_s,distance_m,energy_J,smoothness,chatter,"
       "chatter_worst_joint" << (curve ? ",heldout_fitness" : "") << "\n";
  for (const GenerationRecord& r : history) {
    const MotionMetrics& m = r.champion.mean;
    s << r.generation << ',' << r.evaluations << ',' << r.best << ',' << r.mean << ',' << r.champion.reached << ','
      << r.champion.episodes << ',' << m.time << ',' << m.distance << ',' << m.energy << ',' << m.smoothness << ','
      << m.chatter << ',' << m.chatter_worst_joint;
    if (curve) {
      s << ',';
      if (const auto it = curve->find(r.generation); it != curve->end()) s << it->second;
    }
    s << '\n';
  }
  return s.str();
}

Json evaluation_json(const Evaluation& e) {
  return {{"fitness", e.fitness}, {"worst", e.worst}, {"episodes", e.episodes}, {"reached", e.reached},
          {"metrics", metrics_json(e.mean)}, {"largest_metrics", metrics_json(e.largest)},
          {"fitness_by_kind", fitness_by_kind_json(e)}};
}

Json alpha_json(const Robot& robot, const RunConfig& c, const GainProblem& problem, const Individual& champion,
                const std::optional<Evaluation>& heldout) {
  const Evaluation& e = champion.evaluation;
  Json j = {{"robot", robot.model.name},
          {"fitness", {{"name", fitness_name(c.fitness)}, {"value", e.fitness}, {"worst", e.worst},
                       {"episodes", e.episodes}, {"reached", e.reached}}},
          {"metrics", metrics_json(e.mean)},
          {"largest_metrics", metrics_json(e.largest)},
          {"fitness_by_kind", fitness_by_kind_json(e)},
          {"seed", c.seed},
          {"config", result_config(c)},
          {"gains", gains_json(robot, problem.gains(champion.genes))}};
  if (heldout) j["heldout"] = evaluation_json(*heldout);
  return j;
}

// The champion on the held-out episodes, its episodes evaluated in parallel.
Evaluation judged(const GainProblem& judge, const Individual& champion, int threads) {
  std::vector<Individual> one{{champion.genes, {}}};
  judge.evaluate_all(one, threads);
  return one.front().evaluation;
}

// Continues from the checkpoint in `dir` when asked to and there is one, else starts afresh; the
// held-out curve so far.
HeldoutCurve start_or_resume(Optimizer& optimizer, const RunConfig& c, const fs::path& checkpoint, bool resume) {
  std::error_code ec;
  if (resume && fs::exists(fs::symlink_status(checkpoint, ec))) {
    const std::string where = checkpoint.string();
    const Json run = restore_checkpoint(optimizer, read_json_file(where), where, result_config(c));
    return curve_from_json(run, key_path(where, "run"));
  }
  if (resume) std::cerr << "jointly: no checkpoint in " << checkpoint.parent_path().string() << ", starting afresh\n";
  optimizer.start(c.threads);
  return {};
}

void run(EvolveCommand cmd) {
  RunConfig c = read_run_config(cmd.config_file);
  if (cmd.seed) c.seed = *cmd.seed;
  if (cmd.threads) c.threads = *cmd.threads;
  if (!cmd.out.empty()) c.output = cmd.out;
  if (cmd.pause_after > 0 && c.optimizer != "ga") throw InputError("--pause-after: only the GA can be paused and resumed");
  const Robot robot = load_robot(c.robot, c.profile.empty() ? std::nullopt : std::optional(c.profile));
  GainProblem gain_problem(Evaluator(robot, c.scenario, c.fitness), c.gene_min, c.gene_max, c.seed);
  std::optional<GainProblem> judge;
  if (has_heldout(c.scenario)) judge.emplace(heldout_evaluator(robot, c.scenario, c.fitness, c.seed), c.gene_min, c.gene_max);
  const Genes start = gain_problem.genes(robot.default_gains);
  const std::unique_ptr<Optimizer> optimizer = make_optimizer(c, std::move(gain_problem), start);
  const fs::path dir(c.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(c.output + ": cannot create the output directory");
  check_writable_directory(c.output);  // before the first evaluation, not at the first checkpoint

  const fs::path checkpoint = dir / "checkpoint.json";
  HeldoutCurve curve;
  auto save = [&] {
    const Json run = judge ? Json{{"heldout_curve", curve_json(curve)}} : Json(nullptr);
    write_json_atomically(checkpoint.string(), checkpoint_json(*optimizer, result_config(c), run));
  };
  auto judge_champion = [&] {
    const int generation = optimizer->history().back().generation;
    if (judge && c.heldout_every > 0 && generation % c.heldout_every == 0)
      curve[generation] = judged(*judge, optimizer->champion(), c.threads).fitness;
  };
  ProgressBar bar(optimizer->budget());
  curve = start_or_resume(*optimizer, c, checkpoint, cmd.resume);
  if (!cmd.resume || curve.empty()) judge_champion();
  const long evaluations_before = optimizer->evaluations();
  if (!optimizer->history().empty()) bar.update(evaluations_before, fitness_detail(optimizer->history().back(), 0));
  optimizer->on_record([&](const GenerationRecord& r) {
    bar.update(r.evaluations, fitness_detail(r, bar.rate(r.evaluations - evaluations_before)));
  });
  for (int steps = 0; !optimizer->finished(); ++steps) {
    if (cmd.pause_after > 0 && steps == cmd.pause_after) {
      save();
      bar.finish();
      std::cerr << "paused at generation " << optimizer->history().back().generation << "; continue with --resume\n";
      return;
    }
    optimizer->step(c.threads);
    judge_champion();
    const int generation = optimizer->history().back().generation;
    if (optimizer->pausable() && c.checkpoint_every > 0 && generation % c.checkpoint_every == 0) save();
  }
  bar.finish();
  if (optimizer->pausable()) save();
  const Individual& champion = optimizer->champion();
  const GainProblem& problem = *optimizer->problem().extract<GainProblem>();
  const std::string alpha_path = (dir / "alpha.json").string();
  std::optional<Evaluation> heldout;
  if (judge) heldout = judged(*judge, champion, c.threads);
  write_files_atomically({{(dir / "history.csv").string(), history_csv(optimizer->history(), judge ? &curve : nullptr)},
                          {alpha_path, json_output_text(alpha_json(robot, c, problem, champion, heldout), alpha_path)}});
  std::cout << "champion " << fitness_name(c.fitness) << " fitness " << champion.evaluation.fitness << " ("
            << champion.evaluation.reached << "/" << champion.evaluation.episodes << " episodes reached); wrote "
            << alpha_path << " and history.csv\n";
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
