// `jointly robot`: what the agents will act on, in the world frame.
#include "cli_common.hpp"

#include <jointly/runs/commands.hpp>
#include <jointly/robots/shape_json.hpp>
#include <jointly/runs/output.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

namespace jointly {
namespace {

struct RobotCommand {
  RobotOptions robot;
  std::string posture;
  std::string q_file;
  bool json = false;
};

Json describe(const Robot& robot, const std::string& posture_name, const Data& data) {
  const Model& model = robot.model;
  Json joints = Json::array();
  for (int i = 0; i < model.size(); ++i) {
    const JointModel& j = model.joints[i];
    Json joint = {{"name", j.name},
                  {"type", j.type == JointType::revolute ? "revolute" : "prismatic"},
                  {"max_speed", j.max_speed},
                  {"q", data.q[i]}};
    // A continuous joint has no position limits: the keys are left out (JSON has no infinity).
    if (std::isfinite(j.lower)) joint["lower"] = j.lower;
    if (std::isfinite(j.upper)) joint["upper"] = j.upper;
    joints.push_back(joint);
  }
  // Every collision shape in the world frame, with its link, and the self-collision pairs by link.
  const Json collision = world_shapes_json(model, robot.collision, data);
  Json pairs = Json::array();
  for (const auto& [j, k] : robot.collision.self_pairs)
    pairs.push_back({robot.collision.shapes[j].link, robot.collision.shapes[k].link});
  Json frames = Json::object();
  for (const LinkFrame& link : model.links) frames[link.name] = json_of(link_world_frame(model, data, link).translation);
  return {{"robot", model.name},
          {"posture", posture_name},
          {"root_link", model.root_link},
          {"hand_link", robot.hand_link},
          {"hand", json_of(world_point(model, data, robot.hand))},
          {"total_mass", model.total_mass()},
          {"com", json_of(center_of_mass(model, data))},
          {"joints", joints},
          {"frames", frames},
          {"collision", collision},
          {"self_collision_pairs", pairs}};
}

void print_table(const Json& d) {
  std::cout << "robot " << d["robot"].get<std::string>() << " in posture " << d["posture"].get<std::string>()
            << " (root link " << d["root_link"].get<std::string>() << ", hand " << d["hand_link"].get<std::string>()
            << ")\n";
  std::cout << std::fixed << std::setprecision(4);
  std::cout << "total mass " << d["total_mass"].get<double>() << " kg, COM " << d["com"].dump() << " m\n\n";
  std::cout << std::left << std::setw(20) << "joint" << std::right << std::setw(10) << "q" << std::setw(10) << "lower"
            << std::setw(10) << "upper" << std::setw(10) << "speed" << "\n";
  for (const Json& j : d["joints"]) {
    auto num = [&j](const char* key, const char* none) {
      return j.contains(key) ? std::to_string(j[key].get<double>()).substr(0, 7) : std::string(none);
    };
    std::cout << std::left << std::setw(20) << j["name"].get<std::string>() << std::right << std::setw(10)
              << num("q", "") << std::setw(10) << num("lower", "-inf") << std::setw(10) << num("upper", "inf")
              << std::setw(10) << num("max_speed", "") << "\n";
  }
  std::cout << "\n" << d["collision"].size() << " collision shapes, " << d["self_collision_pairs"].size()
            << " self-collision pairs\n";
  std::cout << "\n" << std::left << std::setw(20) << "link frame" << "world position (m)\n";
  for (const auto& [name, p] : d["frames"].items())
    std::cout << std::setw(20) << name << std::right << std::setw(10) << p[0].get<double>() << std::setw(10)
              << p[1].get<double>() << std::setw(10) << p[2].get<double>() << std::left << "\n";
}

void run(const RobotCommand& c) {
  const Robot robot = load_robot(c.robot);
  const std::string posture_name = c.posture.empty() ? robot.start_posture : c.posture;
  Eigen::VectorXd q = posture(robot, posture_name, "--posture");
  if (!c.q_file.empty()) q = with_joint_values(robot, q, read_json_file(c.q_file), c.q_file);
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, q);
  forward_kinematics(robot.model, data);
  const Json d = describe(robot, posture_name, data);
  if (c.json)
    std::cout << json_output_text(d, "robot");
  else
    print_table(d);
}

}  // namespace

void add_robot_command(CLI::App& app) {
  auto options = std::make_shared<RobotCommand>();
  CLI::App* cmd = app.add_subcommand("robot", "Show a robot: joints and limits, mass, COM, link frames in the world");
  add_robot_options(*cmd, options->robot);
  cmd->add_option("--posture", options->posture, "named posture (default: the profile's start posture)");
  cmd->add_option("--q", options->q_file, "JSON file {\"joint name\": value} applied over the posture");
  cmd->add_flag("--json", options->json, "print JSON instead of a table (a continuous joint has no lower/upper)");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
