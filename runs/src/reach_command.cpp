// `jointly reach`: one episode from the start posture to a target, or along a task's waypoints.
#include "cli_common.hpp"

#include <jointly/core/episode.hpp>
#include <jointly/core/error.hpp>
#include <jointly/fitness/fitness.hpp>
#include <jointly/fitness/metrics.hpp>
#include <jointly/fitness/scenario.hpp>
#include <jointly/fitness/task_file.hpp>
#include <jointly/runs/commands.hpp>
#include <jointly/runs/episode_file.hpp>
#include <jointly/robots/shape_json.hpp>
#include <jointly/runs/output.hpp>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

namespace jointly {
namespace {

// --speed, --speed-profile, --duration, --speed-mode as given (0 / empty: not given).
struct SpeedOptions {
  double speed = 0;
  std::string profile;
  double duration = 0;
  std::string mode;
};

struct ReachCommand {
  RobotOptions robot;
  std::vector<std::string> target;
  std::string task_file;
  SpeedOptions speed;
  std::string alpha_file;
  std::string failed;  // comma separated
  std::string posture;
  EpisodeOptions episode;
  std::string out_file;
  bool json = false;
  std::string self_collision = "on";
  std::string avoidance = "on";
};

// Sets `key` to a clearance where one was measured (infinity otherwise: JSON has none).
void put_clearance(Json& j, const char* key, double clearance) {
  if (std::isfinite(clearance)) j[key] = clearance;
}

// The profile the speed options ask for; a combination that says nothing sensible is an InputError.
SpeedProfile speed_profile_of(const SpeedOptions& o) {
  SpeedProfile p;
  const std::string profile = o.profile.empty() && o.speed > 0 ? "constant" : o.profile;
  if (profile.empty()) {
    if (o.duration > 0) throw InputError("--duration: needs --speed-profile minimum_jerk");
    if (!o.mode.empty()) throw InputError("--speed-mode " + o.mode + ": needs --speed or --speed-profile");
    return p;
  }
  p.shape = *speed_shape_named(profile);  // the option's check admits these names only
  if (!o.mode.empty()) p.mode = *speed_mode_named(o.mode);
  if (p.shape == SpeedProfile::Shape::constant) {
    if (o.speed == 0) throw InputError("--speed-profile constant: needs --speed V");
    if (o.duration > 0) throw InputError("--duration: not used by --speed-profile constant");
    p.speed = o.speed;
  } else {
    if (o.duration == 0) throw InputError("--speed-profile minimum_jerk: needs --duration T");
    if (o.speed > 0) throw InputError("--speed: not used by --speed-profile minimum_jerk");
    p.duration = o.duration;
  }
  return p;
}

Json summary_json(const Robot& robot, const Task& task, const Episode& e, const MotionMetrics& m,
                  const WorstReversingJoint& worst) {
  Json j = {{"robot", robot.model.name},
            {"target", json_of(task.target())},
            {"outcome", outcome_name(e.outcome)},
            {"cycles", e.cycles},
            {"final_distance", e.final_distance},
            {"max_foot_slip", e.max_foot_slip},
            {"max_foot_tilt", e.max_foot_tilt},
            {"min_support_margin", e.min_support_margin},
            {"vetoed_cycles", e.vetoed_cycles},
            {"detours", e.detours},
            {"waypoints", task.waypoints.size()},
            {"waypoints_passed", e.waypoints_passed},
            {"max_path_deviation", m.max_path_deviation},
            {"mean_path_deviation", m.mean_path_deviation},
            {"chatter", m.chatter},
            {"chatter_worst_joint", m.chatter_worst_joint}};
  put_worst_reversing_joint(j, robot.model, worst);
  put_clearance(j, "min_clearance_obstacles", e.min_clearance_obstacles);
  put_clearance(j, "min_clearance_self", e.min_clearance_self);
  if (task.speed.shape != SpeedProfile::Shape::none) {
    j["speed"] = speed_profile_json(task.speed);
    j["speed_rms_error"] = m.speed_error;
    j["speed_saturated_cycles"] = e.speed_saturated_cycles;
  }
  return j;
}

// --target X Y Z or --task FILE: exactly one; the speed options, when they give a profile, over
// the task's.
Task task_of(const ReachCommand& c) {
  if (c.target.empty() == c.task_file.empty()) throw InputError("reach: give one of --target X Y Z and --task FILE");
  Task task = c.task_file.empty() ? point_task(parse_point(c.target, "--target")) : load_task(c.task_file);
  if (const SpeedProfile p = speed_profile_of(c.speed); p.shape != SpeedProfile::Shape::none) task.speed = p;
  return task;
}

// The skeleton for pictures: the root body, then each joint's body, with its parent's index.
Json skeleton_json(const Model& model) {
  Json names = Json::array({model.root_link}), parents = Json::array({-1});
  for (const JointModel& j : model.joints) {
    names.push_back(j.name);
    parents.push_back(j.parent + 1);
  }
  return {{"bodies", names}, {"parents", parents}};
}

// The robot's shapes at the cycle of the episode's smallest clearance (its last cycle where none
// was measured), for the picture of the closest approach.
Json closest_approach_json(const Robot& robot, const Episode& e) {
  std::size_t closest = e.trace.size() - 1;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < e.trace.size(); ++k)
    if (const double d = std::min(e.trace[k].clearance_obstacles, e.trace[k].clearance_self); d < smallest) {
      smallest = d;
      closest = k;
    }
  Data data = make_data(robot.model);
  set_configuration(robot.model, data, e.trace[closest].q);
  forward_kinematics(robot.model, data);
  Json j = {{"cycle", closest}, {"shapes", world_shapes_json(robot.model, robot.collision, data)}};
  put_clearance(j, "clearance", smallest);
  return j;
}

// The episode file but its trace (episode_file.hpp writes that): the summary, the task, the
// period, the support polygon, the joints, the skeleton and the closest approach.
Json episode_head(const Robot& robot, const Task& task, const Controller& controller, const Episode& e,
                  const MotionMetrics& m, const WorstReversingJoint& worst) {
  Json head = summary_json(robot, task, e, m, worst);
  head["task"] = task_json(task);
  head["period"] = controller.period;
  head["support_polygon"] = Json::array();
  for (const Vec2& v : controller.support.vertices) head["support_polygon"].push_back({v.x(), v.y()});
  if (!controller.support.empty()) head["support_centre"] = {controller.support.centre.x(), controller.support.centre.y()};
  head["joints"] = Json::array();
  for (const JointModel& j : robot.model.joints) head["joints"].push_back(j.name);
  head["skeleton"] = skeleton_json(robot.model);
  if (!robot.collision.empty() && !e.trace.empty()) head["closest_approach"] = closest_approach_json(robot, e);
  return head;
}

std::string mebibytes_up(long double bytes) {
  return std::to_string(static_cast<long long>(std::ceil(bytes / (1 << 20)))) + " MiB";
}

// Before the episode: the largest file that --max-cycles allows (every cycle recorded, every
// number at its widest, every key that any episode of the task writes) must be one view reads.
void check_episode_size(long long max_cycles, const Robot& robot, const Task& task, const Controller& controller,
                        const Eigen::VectorXd& q0) {
  Episode widest;  // of the keys and strings any episode of the task has: the longest outcome name,
  widest.outcome = Outcome::cycle_limit;  // clearances measured, a worst joint of the longest name
  widest.min_clearance_obstacles = widest.min_clearance_self = 0;
  widest.trace.push_back(CycleRecord{q0, Vec3::Zero(), Vec3::Zero()});
  WorstReversingJoint worst;
  for (int i = 0; i < robot.model.size(); ++i)
    if (worst.joint < 0 || robot.model.joints[i].name.size() > robot.model.joints[worst.joint].name.size()) worst = {i, 1};
  const EpisodeSizeBound bound = episode_size_bound(episode_head(robot, task, controller, widest, {}, worst), robot.model,
                                                    task.speed.shape != SpeedProfile::Shape::none, task.speed.mode);
  const long long records = max_cycles + 1;  // the cycles and the final state
  if (bound.bytes(records) <= kMaxEpisodeBytes) return;
  const long long fits = bound.records_within(kMaxEpisodeBytes) - 1;
  throw InputError("--max-cycles " + std::to_string(max_cycles) + ": the episode file (--out) could take up to " +
                   mebibytes_up(bound.bytes(records)) + ", more than the " + mebibytes_up(kMaxEpisodeBytes) +
                   " that jointly view reads; " +
                   (fits >= 1 ? "the largest --max-cycles that fits is " + std::to_string(fits) : "no --max-cycles fits this task"));
}

void run(ReachCommand c) {
  const Task task = task_of(c);
  if (!c.out_file.empty()) {
    std::vector<std::string> inputs = input_files(c.robot);
    for (const std::string* file : {&c.task_file, &c.alpha_file})
      if (!file->empty()) inputs.push_back(*file);
    check_outputs({c.out_file}, inputs);
  }
  Robot robot = load_robot(c.robot);
  robot.self_collision = c.self_collision == "on";
  const Gains gains = c.alpha_file.empty() ? robot.default_gains : read_gains(robot, c.alpha_file);
  const std::vector<int> failed = joint_indices(robot, comma_list(c.failed, "--fail"), "--fail");
  const Eigen::VectorXd& q0 = posture(robot, c.posture.empty() ? robot.start_posture : c.posture, "--posture");
  Controller controller = stance_controller(robot, q0, gains, failed);
  controller.clearance.avoid = c.avoidance == "on";
  // One episode, recorded for reading: its clearances exact even beyond the influence distance
  // (clearance.hpp); the motion is the same with the cull.
  controller.clearance.cull = false;
  c.episode.record = !c.out_file.empty();
  if (c.episode.record) check_episode_size(c.episode.max_cycles, robot, task, controller, q0);
  MetricsRecorder recorder(robot.model, controller.period, task);
  const Episode e = run_episode(robot.model, controller, q0, task, c.episode,
                                [&recorder](const CycleState& s) { recorder.observe(s); });
  const MotionMetrics& m = recorder.metrics();
  const WorstReversingJoint worst = recorder.worst_reversing_joint();
  Json summary = summary_json(robot, task, e, m, worst);
  if (!c.out_file.empty())
    write_episode_file(c.out_file, episode_head(robot, task, controller, e, m, worst), robot.model, e, task.speed.mode);
  if (c.json) {
    std::cout << json_output_text(summary, "summary");
    return;
  }
  std::cout << "outcome " << summary["outcome"].get<std::string>() << " after " << e.cycles << " cycles ("
            << e.cycles * controller.period << " s)\n";
  // A task whose obstacle overlaps the robot where it stands ends before the agents take a step.
  if (e.outcome == Outcome::collided && e.cycles == 0)
    std::cout << "the robot overlaps " << (e.min_clearance_obstacles < 0 ? "an obstacle" : "itself")
              << " in its start posture: no step was taken\n";
  std::cout << "final distance " << e.final_distance << " m, max foot slip " << e.max_foot_slip
            << " m, min support margin " << e.min_support_margin << " m\n"
            << "the held leg vetoed part of the step in " << e.vetoed_cycles << " cycles; stall detours "
            << e.detours << "\n"
            << "chatter " << m.chatter << " reversals/s per joint, worst joint " << m.chatter_worst_joint << "/s";
  if (worst.joint >= 0)
    std::cout << " (" << robot.model.joints[worst.joint].name << ", " << worst.reversals << " reversals in " << m.time << " s)";
  std::cout << "\n";
  if (std::isfinite(e.min_clearance_obstacles) || std::isfinite(e.min_clearance_self))
    std::cout << "min clearance to obstacles " << e.min_clearance_obstacles << " m, between the robot's bodies "
              << e.min_clearance_self << " m\n";
  if (task.waypoints.size() > 1)
    std::cout << "waypoints passed " << e.waypoints_passed << " of " << task.waypoints.size() << ", path deviation mean "
              << m.mean_path_deviation << " m, max " << m.max_path_deviation << " m\n";
  if (task.speed.shape != SpeedProfile::Shape::none)
    std::cout << "hand speed: RMS error " << m.speed_error << " m/s after " << kSpeedSettling
              << " s; out of reach in " << e.speed_saturated_cycles << " cycles\n";
}

}  // namespace

void add_reach_command(CLI::App& app) {
  auto options = std::make_shared<ReachCommand>();
  CLI::App* cmd = app.add_subcommand("reach", "Run one episode: the agents move the hand to a target");
  add_robot_options(*cmd, options->robot);
  CLI::Option* target = cmd->add_option("--target", options->target, "target X Y Z in the world frame (m)")->expected(3);
  cmd->add_option("--task", options->task_file, "task file (JSON: waypoints or a curve, switch_radius, speed, obstacles)")->excludes(target);
  cmd->add_option("--alpha", options->alpha_file, "gains file {\"gains\": {joint: {alpha_target, alpha_com}}}");
  cmd->add_option("--fail", options->failed, "failed agents (joint names, comma separated)");
  cmd->add_option("--posture", options->posture, "start posture (default: the profile's)");
  cmd->add_option("--max-cycles", options->episode.max_cycles, "cycle limit")->capture_default_str()->check(integer_from(1, kMaxCycles));
  cmd->add_option("--tolerance", options->episode.tolerance, "reached below this distance (m)")
      ->capture_default_str()->check(number_from(kMinTolerance, kMaxLength));
  cmd->add_option("--speed", options->speed.speed, "hand speed (m/s): a constant speed profile")
      ->check(number_from(kMinSpeed, kMaxSpeed));
  cmd->add_option("--speed-profile", options->speed.profile, "constant (with --speed) or minimum_jerk (with --duration)")
      ->check(CLI::IsMember({"constant", "minimum_jerk"}));
  cmd->add_option("--duration", options->speed.duration, "minimum_jerk profile: time to the target (s)")
      ->check(number_from(kMinDuration, kMaxDuration));
  cmd->add_option("--speed-mode", options->speed.mode, "speed control: central (eq. 6, one K_s) or distributed (every agent its own)")
      ->check(CLI::IsMember({"central", "distributed"}));
  cmd->add_option("--self-collision", options->self_collision, "keep the robot's bodies clear of each other (default on where the robot has collision shapes)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--avoidance", options->avoidance, "off: clearances are measured (collided ends the episode) but not avoided")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--out", options->out_file, "write the recorded episode (JSON)");
  cmd->add_flag("--json", options->json, "print the summary as JSON");
  cmd->callback([options] { run(*options); });
}

}  // namespace jointly
