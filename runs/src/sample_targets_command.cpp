// `jointly sample-targets`: the workspace sampler (fitness/sampler.hpp) for users: N targets the
// robot certainly reaches (each the hand point of a posture that keeps the feet, the limits and
// the COM), written as a scenario that evolve and compare read; or, with --paths K, N paths, each
// a polyline through K such points (the points are reachable, the lines between them need not be).
#include "cli_common.hpp"

#include <jointly/core/error.hpp>
#include <jointly/fitness/sampler.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

namespace jointly {
namespace {

constexpr int kMaxPathPoints = 20;
// m: the spacing check keeps far inside the task file's own waypoint limit for any path through
// 20 points of the sampling box
constexpr double kMinPathSpacing = 0.005, kMaxPathSpacing = 0.5, kDefaultPathSpacing = 0.03;

struct SampleTargetsCommand {
  RobotOptions robot;
  int n = 10;
  int path_points = 0;  // 0: plain targets
  std::optional<double> spacing;  // with paths; none: kDefaultPathSpacing
  std::uint64_t seed = 1;
  std::string posture;
  std::string out;
};

void run(const SampleTargetsCommand& c) {
  if (c.spacing && c.path_points == 0) throw InputError("--spacing: only with --paths (plain targets have no waypoints)");
  if (!c.out.empty()) check_outputs({c.out}, input_files(c.robot));
  const Robot robot = load_robot(c.robot);
  const Eigen::VectorXd& q0 = posture(robot, c.posture.empty() ? robot.start_posture : c.posture, "--posture");
  const SampleSpec box;
  const int per_episode = std::max(1, c.path_points);
  std::vector<Vec3> points;
  for (const SampledTarget& t : sample_targets(robot, q0, box.low, box.high, c.n * per_episode, c.seed, 0)) points.push_back(t.target);
  Json scenario = {{"name", "sampled-seed-" + std::to_string(c.seed)}};
  if (c.path_points == 0) {
    scenario["targets"] = points_json(points);
  } else {
    Json tasks = Json::array();
    for (auto first = points.begin(); first != points.end(); first += per_episode)
      tasks.push_back({{"curve", {{"polyline", points_json({first, first + per_episode})}, {"spacing", c.spacing.value_or(kDefaultPathSpacing)}}}});
    scenario["tasks"] = std::move(tasks);
  }
  if (!c.posture.empty()) scenario["start_posture"] = c.posture;
  try {  // what the readers would refuse is not written: compare and evolve read it back
    read_scenario(scenario, "the sampled scenario");
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + "; ask for fewer --n or --paths, or a wider --spacing");
  }
  const std::string text = json_output_text(scenario, c.out.empty() ? "stdout" : c.out);
  if (c.out.empty())
    std::cout << text;
  else
    write_file_atomically(c.out, text);
}

}  // namespace

void add_sample_targets_command(CLI::App& app) {
  auto options = std::make_shared<SampleTargetsCommand>();
  CLI::App* cmd = app.add_subcommand(
      "sample-targets",
      "Targets drawn from the workspace: random postures within the limits with both soles on the floor and the COM "
      "projection inside the support polygon, their hand points in the box x 0.15..0.45, y -0.45..0.05, z 0.05..1 m; "
      "written as a scenario (JSON)");
  add_robot_options(*cmd, options->robot);
  cmd->add_option("--n", options->n, "how many targets")->capture_default_str()->check(integer_from(1, kMaxTargets));
  cmd->add_option("--paths", options->path_points, "write paths instead of targets: polylines through this many sampled points")
      ->check(integer_from(2, kMaxPathPoints));
  cmd->add_option("--spacing", options->spacing,
                  "with --paths: the waypoints' spacing along each polyline (m); default " + number_text(kDefaultPathSpacing))
      ->check(number_from(kMinPathSpacing, kMaxPathSpacing));
  cmd->add_option("--seed", options->seed, "the sampler's seed")->capture_default_str()->check(integer_from(0, kMaxSeed));
  cmd->add_option("--posture", options->posture, "start posture (default: the profile's)");
  cmd->add_option("--out", options->out, "write the scenario here (default: stdout)");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
