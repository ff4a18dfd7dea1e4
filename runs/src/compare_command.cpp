// `jointly compare`: several gain sets under every metric on one scenario (by default the
// held-out one that no preset trains on), as a table, JSON and CSV, with how many episodes each
// reached within given chatter bounds (by default the presets': the smoothness goal is every one). The
// JSON also lists every episode of every gain set, so that a miss can be found and run again.
#include "cli_common.hpp"

#include <jointly/core/error.hpp>
#include <jointly/evolve/gain_problem.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace jointly {

std::string_view builtin_heldout_scenario();

namespace {

namespace fs = std::filesystem;

struct CompareCommand {
  RobotOptions robot;
  std::vector<std::string> gains_files;
  std::string scenario_file;
  std::string out;
  int threads = 2;
  std::optional<std::uint64_t> heldout_seed;
  std::string self_collision = "off";
  std::vector<double> chatter_bounds = {0.5, 3.0};  // mean, worst joint
};

struct Row {
  std::string name;
  Evaluation evaluation;
  int within_bounds = 0;  // episodes reached with their chatter within both bounds
  std::vector<EpisodeResult> episodes;  // in the evaluator's order
};

bool within(const EpisodeResult& r, const ChatterBounds& bounds) {
  return r.outcome == Outcome::reached && bounds.excess(r.metrics) == 0;
}

// One episode as `reach --json` would name and measure it: its target (the last waypoint), how
// many waypoints and obstacles its task has, the joints failed in it, and how it ended.
Json episode_json(const Model& model, const EpisodeSpec& spec, const EpisodeResult& r, const ChatterBounds& bounds) {
  Json failed = Json::array();
  for (int i : spec.failed) failed.push_back(model.joints[i].name);
  Json j = {{"target", json_of(spec.task.target())},
            {"waypoints", spec.task.waypoints.size()},
            {"obstacles", spec.task.obstacles.size()},
            {"failed", failed},
            {"outcome", outcome_name(r.outcome)},
            {"final_distance", r.final_distance},
            {"time_s", r.metrics.time},
            {"chatter", r.metrics.chatter},
            {"chatter_worst_joint", r.metrics.chatter_worst_joint},
            {"within_chatter_bounds", within(r, bounds)}};
  put_worst_reversing_joint(j, model, r.worst_joint);
  return j;
}

Json row_json(const Model& model, const std::vector<EpisodeSpec>& specs, const ChatterBounds& bounds, const Row& r) {
  const Evaluation& e = r.evaluation;
  Json j = {{"name", r.name},
            {"episodes", e.episodes},
            {"reached", e.reached},
            {"within_chatter_bounds", r.within_bounds},
            {"fitness", fitness_by_kind_json(e)},
            {"metrics", metrics_json(e.mean)},
            {"largest_metrics", metrics_json(e.largest)}};
  put_collisions(j, e);
  Json& per_episode = j["per_episode"] = Json::array();
  for (std::size_t k = 0; k < r.episodes.size(); ++k) per_episode.push_back(episode_json(model, specs[k], r.episodes[k], bounds));
  return j;
}

// The smallest clearance, where one was measured: in metres for the CSV (else empty) and in
// millimetres for the table (else "-").
std::string clearance_csv(double clearance) {
  if (!std::isfinite(clearance)) return "";
  std::ostringstream s;
  s.precision(10);
  s << clearance;
  return s.str();
}

std::string clearance_mm(double clearance) {
  if (!std::isfinite(clearance)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 1000 * clearance;
  return s.str();
}

std::string csv(const std::vector<Row>& rows) {
  std::ostringstream s;
  s.precision(10);
  s << "name,episodes,reached,within_chatter_bounds";
  for (FitnessKind k : kFitnessKinds) s << ",fitness_" << fitness_name(k);
  s << ",time_s,distance_m,energy_J,smoothness,max_path_deviation_m,mean_path_deviation_m,chatter,chatter_worst_joint,"
       "largest_chatter,largest_chatter_worst_joint,speed_error_mps,collided,min_clearance_m\n";
  for (const Row& r : rows) {
    const Evaluation& e = r.evaluation;
    s << r.name << ',' << e.episodes << ',' << e.reached << ',' << r.within_bounds;
    for (double f : e.fitness_by_kind) s << ',' << f;
    s << ',' << e.mean.time << ',' << e.mean.distance << ',' << e.mean.energy << ',' << e.mean.smoothness << ','
      << e.mean.max_path_deviation << ',' << e.mean.mean_path_deviation << ',' << e.mean.chatter << ',' << e.mean.chatter_worst_joint << ',' << e.largest.chatter << ','
      << e.largest.chatter_worst_joint << ',' << e.mean.speed_error << ',' << e.collided << ','
      << clearance_csv(e.min_clearance) << '\n';
  }
  return s.str();
}

void print_table(const std::string& scenario, const std::vector<Row>& rows) {
  std::cout << "scenario " << scenario << " (fitness: lower is better; a miss costs " << kMissPenalty << ")\n";
  std::cout << std::left << std::setw(28) << "gains" << std::right << std::setw(9) << "reached" << std::setw(11)
            << "in bounds" << std::setw(12)
            << "f_time" << std::setw(12) << "f_dist" << std::setw(12) << "f_energy" << std::setw(9) << "time s"
            << std::setw(9) << "dist m" << std::setw(10) << "energy J" << std::setw(12) << "jerk^2" << std::setw(10)
            << "dev mm" << std::setw(10) << "chatter" << std::setw(12) << "worst jt" << std::setw(12) << "v err mm/s"
            << std::setw(12) << "min clr mm" << "\n";  // mean chatter; the worst joint of the worst episode
  for (const Row& r : rows) {
    const Evaluation& e = r.evaluation;
    std::cout << std::left << std::setw(28) << r.name << std::right << std::setw(6) << e.reached << "/" << std::setw(2)
              << std::left << e.episodes << std::right << std::setw(11) << r.within_bounds << std::setprecision(4)
              << std::setw(12) << e.fitness_by_kind[0]
              << std::setw(12) << e.fitness_by_kind[1] << std::setw(12) << e.fitness_by_kind[2] << std::fixed
              << std::setprecision(2) << std::setw(9) << e.mean.time << std::setw(9) << e.mean.distance
              << std::setw(10) << e.mean.energy << std::scientific << std::setprecision(2) << std::setw(12)
              << e.mean.smoothness << std::fixed << std::setprecision(1) << std::setw(10)
              << 1000 * e.mean.mean_path_deviation << std::setprecision(2) << std::setw(10) << e.mean.chatter
              << std::setw(12) << e.largest.chatter_worst_joint << std::setprecision(1) << std::setw(12)
              << 1000 * e.mean.speed_error << std::setw(12) << clearance_mm(e.min_clearance)
              << std::defaultfloat << "\n";
  }
}

// --out FILE names FILE.json and FILE.csv; FILE may end in either.
fs::path output_base(const std::string& out) {
  fs::path base(out);
  if (base.extension() == ".json" || base.extension() == ".csv") base.replace_extension();
  return base;
}

// The scenario's episodes, or with a seed the held-out judge of a run with that seed: its
// "heldout" file's episodes and the sampled held-out stream (gain_problem.hpp), so that a run's
// champion and other gain sets meet exactly the episodes the run judged it on. Every kind is
// reported, whichever the evaluator is built for.
Evaluator judge(const Robot& robot, const Scenario& scenario, std::optional<std::uint64_t> heldout_seed) {
  if (!heldout_seed) return Evaluator(robot, scenario, FitnessKind::energy);
  if (!has_heldout(scenario))
    throw InputError("--heldout-seed: the scenario '" + scenario.name + "' has no held-out episodes (no \"heldout\" file, no \"sample\" block)");
  return heldout_evaluator(robot, scenario, FitnessKind::energy, *heldout_seed);
}

void run(const CompareCommand& c) {
  const fs::path base = output_base(c.out);
  if (!c.out.empty()) {
    std::vector<std::string> inputs = input_files(c.robot);
    inputs.insert(inputs.end(), c.gains_files.begin(), c.gains_files.end());
    if (!c.scenario_file.empty()) inputs.push_back(c.scenario_file);
    check_outputs({base.string() + ".json", base.string() + ".csv"}, inputs);
  }
  Robot robot = load_robot(c.robot);
  robot.self_collision = c.self_collision == "on";
  const Scenario scenario = c.scenario_file.empty()
                                ? read_scenario(Json::parse(builtin_heldout_scenario()), "built-in held-out scenario")
                                : load_scenario(c.scenario_file);
  std::vector<Row> rows;
  std::vector<Gains> gains;
  for (const std::string& file : c.gains_files) {
    rows.emplace_back().name = file;
    gains.push_back(file == "default" ? robot.default_gains : read_gains(robot, file));
  }
  const Evaluator evaluator = judge(robot, scenario, c.heldout_seed);
  const ChatterBounds bounds{c.chatter_bounds[0], c.chatter_bounds[1]};
  // Every episode of every gain set is a task of its own, so that one gain set uses every thread.
  const std::size_t per_row = evaluator.episodes().size();
  std::vector<EpisodeResult> results(rows.size() * per_row);
  tbb::task_arena arena(c.threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, results.size(), [&](std::size_t k) {
      results[k] = evaluator.run(gains[k / per_row], evaluator.episodes()[k % per_row]);
    });
  });
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto first = results.begin() + static_cast<std::ptrdiff_t>(k * per_row);
    rows[k].episodes.assign(first, first + static_cast<std::ptrdiff_t>(per_row));
    rows[k].evaluation = evaluator.aggregate(rows[k].episodes);
    for (const EpisodeResult& r : rows[k].episodes) rows[k].within_bounds += within(r, bounds);
  }
  if (!c.out.empty()) {
    Json j = {{"scenario", scenario_json(scenario)}, {"rows", Json::array()}};
    if (c.heldout_seed) j["heldout_seed"] = *c.heldout_seed;
    j["chatter_bounds"] = {{"mean", bounds.mean}, {"worst_joint", bounds.worst_joint}};
    for (const Row& r : rows) j["rows"].push_back(row_json(robot.model, evaluator.episodes(), bounds, r));
    const std::string json_path = base.string() + ".json";
    write_files_atomically({{json_path, json_output_text(j, json_path)}, {base.string() + ".csv", csv(rows)}});
  }
  print_table(scenario.name, rows);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareCommand>();
  CLI::App* cmd = app.add_subcommand("compare", "Evaluate gain sets under every metric on a scenario");
  add_robot_options(*cmd, options->robot);
  cmd->add_option("gains", options->gains_files, "alpha.json / gains files, or 'default' for the profile's gains")
      ->required();
  cmd->add_option("--scenario", options->scenario_file, "scenario (JSON); default: the built-in held-out HRP-2 set");
  cmd->add_option("--heldout-seed", options->heldout_seed,
                  "judge on the held-out episodes that `evolve` with this seed judges its champion on");
  cmd->add_option("--out", options->out, "write FILE.json and FILE.csv, both or neither (FILE may end in .json or .csv)");
  cmd->add_option("--self-collision", options->self_collision,
                  "keep the robot's bodies clear of each other, as reach does by default and the presets train (off: as a run config without \"self_collision\")")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--chatter-bounds", options->chatter_bounds,
                  "MEAN WORST: count the reached episodes whose chatter and worst joint's chatter (reversals per "
                  "second) are within both")
      ->expected(2)
      ->capture_default_str()
      ->check(number_from(kMinChatterBound, kMaxChatterBound));
  cmd->add_option("--threads", options->threads, "evaluation threads")->capture_default_str()->check(integer_from(1, kMaxThreads));
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
