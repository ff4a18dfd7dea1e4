#include <jointly/fitness/scenario.hpp>

#include <jointly/core/error.hpp>

namespace jointly {

SpeedProfile read_speed_profile(const Json& json, const std::string& where) {
  require_object(json, where, {"profile", "speed", "duration", "mode"});
  SpeedProfile p;
  const std::string profile_where = key_path(where, "profile");
  const std::string profile = text(required(json, "profile", where), profile_where);
  const auto shape = speed_shape_named(profile);
  if (!shape) throw InputError(profile_where + ": unknown speed profile '" + profile + "' (constant or minimum-jerk)");
  p.shape = *shape;
  const bool constant = p.shape == SpeedProfile::Shape::constant;
  const char* needed = constant ? "speed" : "duration";
  const char* unused = constant ? "duration" : "speed";
  if (json.contains(unused))
    throw InputError(key_path(where, unused) + ": not used by the " + profile + " profile");
  const Json& value = required(json, needed, where);
  if (constant)
    p.speed = number_within(value, key_path(where, needed), kMinSpeed, kMaxSpeed);
  else
    p.duration = number_within(value, key_path(where, needed), kMinDuration, kMaxDuration);
  if (json.contains("mode")) {
    const std::string mode_where = key_path(where, "mode");
    const std::string mode = text(json["mode"], mode_where);
    const auto m = speed_mode_named(mode);
    if (!m) throw InputError(mode_where + ": unknown speed mode '" + mode + "' (central or distributed)");
    p.mode = *m;
  }
  return p;
}

Json speed_profile_json(const SpeedProfile& p) {
  Json j = {{"profile", speed_shape_name(p.shape)}, {"mode", speed_mode_name(p.mode)}};
  if (p.shape == SpeedProfile::Shape::constant) j["speed"] = p.speed;
  else j["duration"] = p.duration;
  return j;
}

Scenario read_scenario(const Json& json, const std::string& where) {
  require_object(json, where, {"name", "start_posture", "targets", "failure_sets", "max_cycles", "tolerance", "speed"});
  Scenario s;
  s.source = where;
  if (json.contains("name")) s.name = text(json["name"], key_path(where, "name"));
  if (json.contains("start_posture")) s.start_posture = text(json["start_posture"], key_path(where, "start_posture"));
  const std::string targets_where = key_path(where, "targets");
  const Json& targets = array(required(json, "targets", where), targets_where, "[x, y, z]");
  if (targets.empty() || targets.size() > kMaxTargets)
    throw InputError(targets_where + ": expected 1 to " + std::to_string(kMaxTargets) + " targets, got " + std::to_string(targets.size()));
  for (std::size_t k = 0; k < targets.size(); ++k)
    s.targets.push_back(vec3(targets[k], key_path(targets_where, "[" + std::to_string(k) + "]")));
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
  return s;
}

Scenario load_scenario(const std::string& path) { return read_scenario(read_json_file(path), path); }

Json scenario_json(const Scenario& s) {
  Json targets = Json::array();
  for (const Vec3& t : s.targets) targets.push_back({t.x(), t.y(), t.z()});
  Json j = {{"name", s.name}, {"targets", targets}, {"failure_sets", s.failure_sets},
            {"max_cycles", s.episode.max_cycles}, {"tolerance", s.episode.tolerance}};
  if (!s.start_posture.empty()) j["start_posture"] = s.start_posture;
  if (s.speed.shape != SpeedProfile::Shape::none) j["speed"] = speed_profile_json(s.speed);
  return j;
}

std::vector<EpisodeSpec> scenario_episodes(const Robot& robot, const Scenario& scenario) {
  std::vector<std::vector<int>> sets{{}};
  for (std::size_t k = 0; k < scenario.failure_sets.size(); ++k)
    sets.push_back(joint_indices(robot, scenario.failure_sets[k], key_path(scenario.source, "failure_sets[" + std::to_string(k) + "]")));
  std::vector<EpisodeSpec> episodes;
  for (const auto& failed : sets)
    for (const Vec3& t : scenario.targets) episodes.push_back({t, failed});
  return episodes;
}

}  // namespace jointly
