// Scenarios: the episodes a set of gains is judged on.
//
// JSON: {"name": text, "start_posture": name (default: the robot's), "targets": [[x, y, z], ...],
//        "failure_sets": [["JOINT", ...], ...], "max_cycles": N, "tolerance": m}
// Every target is run once with every agent working, and once more per failure set.
#pragma once

#include <jointly/core/episode.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/robots/robot.hpp>

#include <string>
#include <vector>

namespace jointly {

struct Scenario {
  std::string name;
  std::string start_posture;  // empty: the robot's
  std::vector<Vec3> targets;
  std::vector<std::vector<std::string>> failure_sets;
  EpisodeOptions episode;
};

Scenario read_scenario(const Json& json, const std::string& where);
Scenario load_scenario(const std::string& path);
Json scenario_json(const Scenario& scenario);

// One episode of a scenario: a target and the agents that are failed in it.
struct EpisodeSpec {
  Vec3 target;
  std::vector<int> failed;
};

// The episodes of a scenario on a robot; unknown joints in failure sets are an InputError.
std::vector<EpisodeSpec> scenario_episodes(const Robot& robot, const Scenario& scenario);

}  // namespace jointly
