#include <jointly/fitness/scenario.hpp>

#include <jointly/core/error.hpp>
#include <jointly/fitness/task_file.hpp>

#include <filesystem>

namespace jointly {
namespace {

const Json& bounded_list(const Json& value, const std::string& where, std::string_view what) {
  const Json& list = array(value, where, what);
  if (list.size() > kMaxTargets)
    throw InputError(where + ": at most " + std::to_string(kMaxTargets) + " targets and tasks, got " + std::to_string(list.size()));
  return list;
}

void read_targets_and_tasks(const Json& json, const std::string& where, Scenario& s, bool sampled) {
  const std::string targets_where = key_path(where, "targets"), tasks_where = key_path(where, "tasks");
  if (sampled && !json.contains("tasks") && !json.contains("targets")) return;
  if (!json.contains("tasks")) required(json, "targets", where);
  const Json empty = Json::array();
  const Json& targets = json.contains("targets") ? bounded_list(json["targets"], targets_where, "[x, y, z]") : empty;
  const Json& tasks = json.contains("tasks") ? bounded_list(json["tasks"], tasks_where, "tasks") : empty;
  if ((targets.empty() && tasks.empty() && !sampled) || targets.size() + tasks.size() > kMaxTargets)
    throw InputError((tasks.empty() ? targets_where : where) + ": expected 1 to " + std::to_string(kMaxTargets) + " targets and tasks, got " +
                     std::to_string(targets.size() + tasks.size()));
  for (std::size_t k = 0; k < targets.size(); ++k)
    s.targets.push_back(vec3(targets[k], key_path(targets_where, "[" + std::to_string(k) + "]")));
  std::size_t waypoints = 0;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const std::string at = key_path(tasks_where, "[" + std::to_string(k) + "]");
    s.tasks.push_back(read_task(tasks[k], at));
    waypoints += s.tasks.back().waypoints.size();
    if (waypoints > kMaxScenarioWaypoints)
      throw InputError(at + ": more than " + std::to_string(kMaxScenarioWaypoints) + " waypoints in all tasks");
  }
}

SampleSpec read_sample(const Json& json, const std::string& where) {
  require_object(json, where, {"targets", "heldout_targets", "failures", "resample", "box"});
  SampleSpec s;
  s.targets = static_cast<int>(integer_within(required(json, "targets", where), key_path(where, "targets"), 1, kMaxTargets));
  s.heldout_targets = s.targets;
  read_integer(json, "heldout_targets", where, 1, kMaxTargets, s.heldout_targets);
  if (json.contains("failures")) {
    const std::string at = key_path(where, "failures");
    const Json& f = json["failures"];
    require_object(f, at, {"count", "pool"});
    if (f.contains("count")) {
      const std::string count_where = key_path(at, "count");
      const Json& count = array(f["count"], count_where, "[fewest, most]");
      if (count.size() != 2) throw InputError(count_where + ": expected [fewest, most], got " + shown(count));
      s.failures_min = static_cast<int>(integer_within(count[0], count_where + "[0]", 0, kMaxFailureSets));
      s.failures_max = static_cast<int>(integer_within(count[1], count_where + "[1]", s.failures_min, kMaxFailureSets));
    }
    if (f.contains("pool")) {
      const std::string pool_where = key_path(at, "pool");
      const Json& pool = array(f["pool"], pool_where, "joint names");
      for (std::size_t k = 0; k < pool.size(); ++k) s.pool.push_back(text(pool[k], pool_where + "[" + std::to_string(k) + "]"));
    }
  }
  if (json.contains("resample")) s.per_generation = either(json["resample"], key_path(where, "resample"), "generation", "never");
  if (json.contains("box")) {
    const std::string at = key_path(where, "box");
    const Json& box = array(json["box"], at, "[[x, y, z], [x, y, z]]");
    if (box.size() != 2) throw InputError(at + ": expected [[x, y, z], [x, y, z]], got " + shown(box));
    s.low = vec3(box[0], at + "[0]");
    s.high = vec3(box[1], at + "[1]");
    if ((s.low.array() >= s.high.array()).any()) throw InputError(at + ": the low corner must be below the high one");
  }
  return s;
}

}  // namespace

Scenario read_scenario(const Json& json, const std::string& where) {
  require_object(json, where, {"name", "start_posture", "targets", "tasks", "failure_sets", "max_cycles", "tolerance", "speed",
                               "obstacles", "sample", "heldout"});
  Scenario s;
  s.source = where;
  if (json.contains("name")) s.name = text(json["name"], key_path(where, "name"));
  if (json.contains("start_posture")) s.start_posture = text(json["start_posture"], key_path(where, "start_posture"));
  if (json.contains("sample")) s.sample = read_sample(json["sample"], key_path(where, "sample"));
  if (json.contains("heldout")) s.heldout = text(json["heldout"], key_path(where, "heldout"));
  read_targets_and_tasks(json, where, s, s.sample.targets > 0);
  if (json.contains("failure_sets")) {
    const std::string at = key_path(where, "failure_sets");
    const Json& sets = array(json["failure_sets"], at, "lists of joint names");
    if (sets.size() > kMaxFailureSets)
      throw InputError(at + ": at most " + std::to_string(kMaxFailureSets) + " failure sets, got " + std::to_string(sets.size()));
    for (std::size_t k = 0; k < sets.size(); ++k) {
      const std::string set_where = key_path(at, "[" + std::to_string(k) + "]");
      const Json& set = array(sets[k], set_where, "joint names");
      std::vector<std::string> names;
      for (std::size_t n = 0; n < set.size(); ++n) names.push_back(text(set[n], key_path(set_where, "[" + std::to_string(n) + "]")));
      s.failure_sets.push_back(names);
    }
  }
  read_integer(json, "max_cycles", where, 1, kMaxCycles, s.episode.max_cycles);
  if (json.contains("tolerance"))
    s.episode.tolerance = number_within(json["tolerance"], key_path(where, "tolerance"), kMinTolerance, kMaxLength);
  if (json.contains("speed")) s.speed = read_speed_profile(json["speed"], key_path(where, "speed"));
  if (json.contains("obstacles")) s.obstacles = read_obstacles(json["obstacles"], key_path(where, "obstacles"));
  return s;
}

Scenario load_scenario(const std::string& path) {
  Scenario s = read_scenario(read_json_file(path), path);
  if (!s.heldout.empty()) s.heldout = relative_to(std::filesystem::path(path).parent_path().string(), s.heldout);
  return s;
}

Json scenario_json(const Scenario& s) {
  Json j = {{"name", s.name}, {"failure_sets", s.failure_sets}, {"max_cycles", s.episode.max_cycles},
            {"tolerance", s.episode.tolerance}};
  if (!s.targets.empty()) j["targets"] = points_json(s.targets);
  if (!s.tasks.empty()) {
    j["tasks"] = Json::array();
    for (const Task& t : s.tasks) j["tasks"].push_back(task_json(t));
  }
  if (!s.start_posture.empty()) j["start_posture"] = s.start_posture;
  if (s.speed.shape != SpeedProfile::Shape::none) j["speed"] = speed_profile_json(s.speed);
  if (!s.obstacles.empty()) j["obstacles"] = obstacles_json(s.obstacles);
  if (s.sample.targets > 0)
    j["sample"] = {{"targets", s.sample.targets}, {"heldout_targets", s.sample.heldout_targets},
                   {"failures", {{"count", {s.sample.failures_min, s.sample.failures_max}}, {"pool", s.sample.pool}}},
                   {"resample", s.sample.per_generation ? "generation" : "never"},
                   {"box", points_json({s.sample.low, s.sample.high})}};
  if (!s.heldout.empty()) j["heldout"] = s.heldout;
  return j;
}

std::vector<EpisodeSpec> scenario_episodes(const Robot& robot, const Scenario& scenario) {
  std::vector<std::vector<int>> sets{{}};
  for (std::size_t k = 0; k < scenario.failure_sets.size(); ++k)
    sets.push_back(joint_indices(robot, scenario.failure_sets[k], key_path(scenario.source, "failure_sets[" + std::to_string(k) + "]")));
  // The scenario's speed profile for every target and every task that gives none.
  // And its obstacles besides the task's own.
  auto in_scenario = [&scenario](Task task) {
    if (task.speed.shape == SpeedProfile::Shape::none) task.speed = scenario.speed;
    task.obstacles.insert(task.obstacles.end(), scenario.obstacles.begin(), scenario.obstacles.end());
    return task;
  };
  std::vector<EpisodeSpec> episodes;
  for (const auto& failed : sets) {
    for (const Vec3& t : scenario.targets) episodes.push_back({in_scenario(point_task(t)), failed});
    for (const Task& t : scenario.tasks) episodes.push_back({in_scenario(t), failed});
  }
  return episodes;
}

}  // namespace jointly
