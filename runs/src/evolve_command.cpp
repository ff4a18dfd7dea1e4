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
  bool islands = false;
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
  Json j = {{"fitness", e.fitness}, {"worst", e.worst}, {"episodes", e.episodes}, {"reached", e.reached},
            {"metrics", metrics_json(e.mean)}, {"largest_metrics", metrics_json(e.largest)},
            {"fitness_by_kind", fitness_by_kind_json(e)}};
  put_collisions(j, e);
  return j;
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
  put_collisions(j["fitness"], e);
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

// On islands every one resumes or none: an island whose checkpoint is refused stops the others
// before they wait for it at the first migration.
HeldoutCurve start_or_resume_together(Optimizer& optimizer, const RunConfig& c, const fs::path& checkpoint, bool resume,
                                      const IslandNetwork& network) {
  std::string refused;
  HeldoutCurve curve;
  try {
    curve = start_or_resume(optimizer, c, checkpoint, resume);
  } catch (const InputError& e) {
    refused = e.what();
  }
  if (!network.all(refused.empty()))
    throw InputError(refused.empty() ? "--resume: another island's checkpoint was refused" : refused);
  return curve;
}

std::string islands_csv(const std::vector<IslandReport>& reports) {
  std::ostringstream s;
  s.precision(17);
  s << "island,generation,evaluations,best_fitness,mean_fitness,migrants_in,migrants_out\n";
  for (std::size_t k = 0; k < reports.size(); ++k) {
    auto migration = reports[k].migrations.begin();
    for (const GenerationRecord& r : reports[k].history) {
      int in = 0, out = 0;
      if (migration != reports[k].migrations.end() && migration->generation == r.generation) {
        in = migration->in;
        out = migration->out;
        ++migration;
      }
      s << k << ',' << r.generation << ',' << r.evaluations << ',' << r.best << ',' << r.mean << ',' << in << ',' << out << '\n';
    }
  }
  return s.str();
}

// The files of a finished run, written together; on islands by rank 0, for the best island.
struct RunResult {
  const Individual& champion;
  const std::vector<GenerationRecord>& history;
  std::optional<Evaluation> heldout;  // the champion on the held-out episodes, if any
  const HeldoutCurve* curve;          // history.csv's heldout_fitness column, if any
  std::optional<std::size_t> island;
  std::string islands_csv;
};

void write_result(const Robot& robot, const RunConfig& c, const GainProblem& problem, const fs::path& dir, const RunResult& r) {
  Json alpha = alpha_json(robot, c, problem, r.champion, r.heldout);
  std::vector<OutputFile> files = {{(dir / "history.csv").string(), history_csv(r.history, r.curve)}};
  if (r.island) {
    alpha["island"] = *r.island;
    files.push_back({(dir / "islands.csv").string(), r.islands_csv});
  }
  const std::string alpha_path = (dir / "alpha.json").string();
  files.push_back({alpha_path, json_output_text(alpha, alpha_path)});
  write_files_atomically(files);
  std::cout << "champion " << fitness_name(c.fitness) << " fitness " << r.champion.evaluation.fitness << " ("
            << r.champion.evaluation.reached << "/" << r.champion.evaluation.episodes << " episodes reached"
            << (r.island ? ", island " + std::to_string(*r.island) : std::string()) << "); wrote " << alpha_path
            << (r.island ? ", history.csv and islands.csv\n" : " and history.csv\n");
}

void run(EvolveCommand cmd) {
  RunConfig c = read_run_config(cmd.config_file);
  if (cmd.seed) c.seed = *cmd.seed;
  if (cmd.threads) c.threads = *cmd.threads;
  if (!cmd.out.empty()) c.output = cmd.out;
  if (cmd.pause_after > 0 && c.optimizer != "ga") throw InputError("--pause-after: only the GA can be paused and resumed");
  if (cmd.islands && !IslandNetwork::compiled_in())
    throw InputError("--islands: this jointly was built without MPI (scripts/setup installs libopenmpi-dev; rebuild)");
  const Robot robot = load_robot(c.robot, c.profile.empty() ? std::nullopt : std::optional(c.profile));
  GainProblem gain_problem(Evaluator(robot, c.scenario, c.fitness), c.gene_min, c.gene_max, c.seed);
  std::optional<GainProblem> judge;
  if (has_heldout(c.scenario)) judge.emplace(heldout_evaluator(robot, c.scenario, c.fitness, c.seed), c.gene_min, c.gene_max);
  const Genes start = gain_problem.genes(robot.default_gains);
  std::optional<IslandNetwork> network;
  if (cmd.islands) network.emplace();
  const Island* island = nullptr;
  std::unique_ptr<Optimizer> optimizer;
  if (network) {
    std::unique_ptr<Island> own = make_island(c, std::move(gain_problem), start, *network);
    island = own.get();
    optimizer = polished(c, std::move(own));
  } else {
    optimizer = make_optimizer(c, std::move(gain_problem), start);
  }
  const bool leader = !network || network->rank() == 0;  // prints progress and writes the results
  const fs::path dir(c.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(c.output + ": cannot create the output directory");
  check_writable_directory(c.output);  // before the first evaluation, not at the first checkpoint

  const fs::path checkpoint =
      dir / (network ? "checkpoint-island-" + std::to_string(network->rank()) + ".json" : std::string("checkpoint.json"));
  // One run judges its champion every heldout_every generations (the curve, kept in its
  // checkpoint); islands judge only the final champion of the best island.
  const bool judges_curve = judge && !network;
  HeldoutCurve curve;
  auto save = [&] {
    const Json run = judges_curve ? Json{{"heldout_curve", curve_json(curve)}} : Json(nullptr);
    write_json_atomically(checkpoint.string(), checkpoint_json(*optimizer, result_config(c), run));
  };
  auto judge_champion = [&] {
    if (!judges_curve || optimizer->history().empty()) return;  // NLopt records nothing before its step
    const int generation = optimizer->history().back().generation;
    if (c.heldout_every > 0 && generation % c.heldout_every == 0)
      curve[generation] = judged(*judge, optimizer->champion(), c.threads).fitness;
  };
  ProgressBar bar(optimizer->budget());
  curve = network ? start_or_resume_together(*optimizer, c, checkpoint, cmd.resume, *network)
                  : start_or_resume(*optimizer, c, checkpoint, cmd.resume);
  if (!cmd.resume || curve.empty()) judge_champion();
  const long evaluations_before = optimizer->evaluations();
  if (leader && !optimizer->history().empty()) bar.update(evaluations_before, fitness_detail(optimizer->history().back(), 0));
  optimizer->on_record([&](const GenerationRecord& r) {
    if (leader) bar.update(r.evaluations, fitness_detail(r, bar.rate(r.evaluations - evaluations_before)));
  });
  for (int steps = 0; !optimizer->finished(); ++steps) {
    if (cmd.pause_after > 0 && steps == cmd.pause_after) {
      save();
      if (!leader) return;
      bar.finish();
      std::cerr << "paused at generation " << optimizer->history().back().generation << "; continue with --resume\n";
      return;
    }
    optimizer->step(c.threads);
    judge_champion();
    const int generation = optimizer->history().back().generation;
    if (optimizer->pausable() && c.checkpoint_every > 0 && generation % c.checkpoint_every == 0) save();
  }
  if (leader) bar.finish();
  if (optimizer->pausable()) save();
  const GainProblem& problem = *optimizer->problem().extract<GainProblem>();
  auto heldout = [&](const Individual& champion) {
    return judge ? std::optional<Evaluation>(judged(*judge, champion, c.threads)) : std::nullopt;
  };
  if (!network) {
    const Individual& champion = optimizer->champion();
    write_result(robot, c, problem, dir,
                 {champion, optimizer->history(), heldout(champion), judges_curve ? &curve : nullptr, std::nullopt, ""});
    return;
  }
  const std::vector<IslandReport> reports = gather_reports(*network, *optimizer, island->migrations());
  if (!leader) return;
  const std::size_t best = best_island(reports);
  const Individual& champion = reports[best].champion;
  write_result(robot, c, problem, dir, {champion, reports[best].history, heldout(champion), nullptr, best, islands_csv(reports)});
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
  cmd->add_flag("--islands", options->islands,
                "one island per MPI rank (run under mpirun), migrating as the config's \"migration\" says");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
