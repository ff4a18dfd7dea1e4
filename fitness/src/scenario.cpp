#include <jointly/fitness/scenario.hpp>

#include <jointly/core/error.hpp>

namespace jointly {

Scenario read_scenario(const Json& json, const std::string& where) {
  require_object(json, where, {"name", "start_posture", "targets", "failure_sets", "max_cycles", "tolerance"});
  Scenario s;
  if (json.contains("name")) s.name = text(json["name"], key_path(where, "name"));
  if (json.contains("start_posture")) s.start_posture = text(json["start_posture"], key_path(where, "start_posture"));
  const std::string targets_where = key_path(where, "targets");
  const Json& targets = required(json, "targets", where);
  if (!targets.is_array() || targets.empty()) throw InputError(targets_where + ": expected a non-empty list of [x, y, z]");
  for (std::size_t k = 0; k < targets.size(); ++k)
    s.targets.push_back(vec3(targets[k], key_path(targets_where, "[" + std::to_string(k) + "]")));
  if (json.contains("failure_sets")) {
    const std::string at = key_path(where, "failure_sets");
    if (!json["failure_sets"].is_array()) throw InputError(at + ": expected a list of lists of joint names");
    for (std::size_t k = 0; k < json["failure_sets"].size(); ++k) {
      const std::string set_where = key_path(at, "[" + std::to_string(k) + "]");
      const Json& set = json["failure_sets"][k];
      if (!set.is_array()) throw InputError(set_where + ": expected a list of joint names");
      std::vector<std::string> names;
      for (std::size_t n = 0; n < set.size(); ++n) names.push_back(text(set[n], key_path(set_where, "[" + std::to_string(n) + "]")));
      s.failure_sets.push_back(names);
    }
  }
  read_integer(json, "max_cycles", where, 1, s.episode.max_cycles);
  if (json.contains("tolerance")) {
    s.episode.tolerance = finite_number(json["tolerance"], key_path(where, "tolerance"));
    if (s.episode.tolerance <= 0) throw InputError(key_path(where, "tolerance") + ": must be positive");
  }
  return s;
}

Scenario load_scenario(const std::string& path) { return read_scenario(read_json_file(path), path); }

Json scenario_json(const Scenario& s) {
  Json targets = Json::array();
  for (const Vec3& t : s.targets) targets.push_back({t.x(), t.y(), t.z()});
  Json j = {{"name", s.name}, {"targets", targets}, {"failure_sets", s.failure_sets},
            {"max_cycles", s.episode.max_cycles}, {"tolerance", s.episode.tolerance}};
  if (!s.start_posture.empty()) j["start_posture"] = s.start_posture;
  return j;
}

std::vector<EpisodeSpec> scenario_episodes(const Robot& robot, const Scenario& scenario) {
  std::vector<std::vector<int>> sets{{}};
  for (std::size_t k = 0; k < scenario.failure_sets.size(); ++k)
    sets.push_back(joint_indices(robot, scenario.failure_sets[k], "scenario failure_sets[" + std::to_string(k) + "]"));
  std::vector<EpisodeSpec> episodes;
  for (const auto& failed : sets)
    for (const Vec3& t : scenario.targets) episodes.push_back({t, failed});
  return episodes;
}

}  // namespace jointly
