// `jointly certify`: the reachability oracle (fitness/reachability.hpp) on one target. It is the
// yardstick for the agents, not the controller: a centralised IK over every free joint.
#include "cli_common.hpp"

#include <jointly/fitness/reachability.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/output.hpp>
#include <jointly/runs/run_config.hpp>

#include <cmath>
#include <iostream>
#include <memory>

namespace jointly {
namespace {

constexpr long long kMaxRandomStarts = 10000;

struct CertifyCommand {
  RobotOptions robot;
  std::vector<std::string> target;
  std::string failed;  // comma separated
  std::string posture;
  OracleOptions oracle;
  bool json = false;
};

// The verdict as JSON. "support_margin" (the COM projection's distance inside the support polygon)
// is there only where the robot stands on soles: a fixed-base robot has no polygon to be inside.
Json certify_json(const Robot& robot, const Vec3& target, const Reachability& r) {
  Json posture = Json::object();
  for (int i = 0; i < robot.model.size(); ++i) posture[robot.model.joints[i].name] = r.posture[i];
  Json j = {{"robot", robot.model.name},
            {"target", json_of(target)},
            {"verdict", r.reachable ? "reachable" : "unknown"},
            {"distance", r.check.hand_distance},
            {"foot_position", r.check.foot_position},
            {"foot_rotation", r.check.foot_rotation},
            {"start", r.start},
            {"start_kind", start_kind_name(r.start_kind)},
            {"starts_tried", r.starts_tried},
            {"evaluations", r.evaluations},
            {"posture", posture}};
  if (std::isfinite(r.check.support_margin)) j["support_margin"] = r.check.support_margin;
  return j;
}

void run(const CertifyCommand& c) {
  const Vec3 target = parse_point(c.target, "--target");
  const Robot robot = load_robot(c.robot);
  const std::vector<int> failed = joint_indices(robot, comma_list(c.failed, "--fail"), "--fail");
  const Eigen::VectorXd& q0 = posture(robot, c.posture.empty() ? robot.start_posture : c.posture, "--posture");
  const Reachability r = certify_reachable(robot, q0, failed, target, c.oracle);
  if (c.json) {
    std::cout << json_output_text(certify_json(robot, target, r), "certify");
    return;
  }
  if (!r.reachable) {
    std::cout << "unknown: best distance " << r.check.hand_distance << " m over " << r.starts_tried
              << " starts (a local search: no proof that the target is out of reach)\n";
    return;
  }
  std::cout << "reachable: hand " << r.check.hand_distance << " m from the target, ";
  if (std::isfinite(r.check.support_margin))
    std::cout << "COM margin " << r.check.support_margin << " m, ";
  else
    std::cout << "no support polygon (a fixed base), ";
  std::cout << "held soles within " << r.check.foot_position << " m and " << r.check.foot_rotation << " rad (start "
            << r.start << ", " << start_kind_name(r.start_kind) << ")\n";
  for (int i = 0; i < robot.model.size(); ++i) std::cout << robot.model.joints[i].name << ": " << r.posture[i] << "\n";
}

}  // namespace

void add_certify_command(CLI::App& app) {
  auto options = std::make_shared<CertifyCommand>();
  CLI::App* cmd = app.add_subcommand(
      "certify",
      "Reachability oracle: can the hand reach the target with the feet where they stand, the COM inside the "
      "support polygon and these joints locked? A centralised IK (NLopt SLSQP, global Jacobian, several starts): "
      "the yardstick for the agents, not the controller. Prints 'reachable' with the posture, verified by the "
      "forward kinematics, or 'unknown' with the best distance");
  add_robot_options(*cmd, options->robot);
  cmd->add_option("--target", options->target, "target X Y Z in the world frame (m)")->required()->expected(3);
  cmd->add_option("--fail", options->failed, "locked joints (names, comma separated)");
  cmd->add_option("--posture", options->posture, "start posture (default: the profile's)");
  cmd->add_option("--tolerance", options->oracle.tolerance, "reachable within this distance (m)")
      ->capture_default_str()->check(number_from(kMinTolerance, kMaxLength));
  cmd->add_option("--margin", options->oracle.support_margin, "COM projection at least this far inside the polygon (m)")
      ->capture_default_str()->check(number_from(0, kMaxLength));
  cmd->add_option("--random-starts", options->oracle.random_starts, "starts uniform within the limits")
      ->capture_default_str()->check(integer_from(0, kMaxRandomStarts));
  cmd->add_option("--seed", options->oracle.seed, "seed of the perturbed and random starts")
      ->capture_default_str()->check(integer_from(0, kMaxSeed));
  cmd->add_flag("--json", options->json, "print the answer as JSON (support_margin only where the robot stands on soles)");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
