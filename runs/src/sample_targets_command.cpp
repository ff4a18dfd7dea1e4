// `jointly sample-targets`: the workspace sampler (fitness/sampler.hpp) for users: N targets the
// robot certainly reaches (each the hand point of a posture that keeps the feet, the limits and
// the COM), written as a scenario that evolve and compare read.
#include "cli_common.hpp"

#include <jointly/fitness/sampler.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <iostream>
#include <memory>

namespace jointly {
namespace {

struct SampleTargetsCommand {
  RobotOptions robot;
  int n = 10;
  std::uint64_t seed = 1;
  std::string posture;
  std::string out;
};

void run(const SampleTargetsCommand& c) {
  if (!c.out.empty()) check_writable_file(c.out);
  const Robot robot = load_robot(c.robot);
  const Eigen::VectorXd& q0 = posture(robot, c.posture.empty() ? robot.start_posture : c.posture, "--posture");
  const SampleSpec box;
  std::vector<Vec3> targets;
  for (const SampledTarget& t : sample_targets(robot, q0, box.low, box.high, c.n, c.seed, 0)) targets.push_back(t.target);
  Json scenario = {{"name", "sampled-seed-" + std::to_string(c.seed)}, {"targets", points_json(targets)}};
  if (!c.posture.empty()) scenario["start_posture"] = c.posture;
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
  cmd->add_option("--seed", options->seed, "the sampler's seed")->capture_default_str()->check(integer_from(0, kMaxSeed));
  cmd->add_option("--posture", options->posture, "start posture (default: the profile's)");
  cmd->add_option("--out", options->out, "write the scenario here (default: stdout)");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
