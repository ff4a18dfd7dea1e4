// Scenarios: the episodes a set of gains is judged on.
//
// JSON: {"name": text, "start_posture": name (default: the robot's), "targets": [[x, y, z], ...],
//        "failure_sets": [["JOINT", ...], ...], "max_cycles": N, "tolerance": m,
//        "speed": {"profile": "constant", "speed": m/s, "mode": "central" | "distributed"}
//               | {"profile": "minimum-jerk", "duration": s, "mode": ...}}
// Every target is run once with every agent working, and once more per failure set, at the
// scenario's hand speed if it gives one ("mode" defaults to central; see core/speed.hpp).
// Ranges: 1 to 10000 targets, each coordinate within +-1000 m (kMaxLength); at most 1000 failure
// sets; max_cycles 1 to 1000000; tolerance 1e-9 to 1000 m; speed 1e-6 to 100 m/s; duration
// 0.001 to 10000 s.
// The same ranges hold for reach's --target, --max-cycles, --tolerance, --speed and --duration.
#pragma once

#include <jointly/core/episode.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/robots/robot.hpp>

#include <string>
#include <vector>

namespace jointly {

constexpr std::size_t kMaxTargets = 10000;
constexpr std::size_t kMaxFailureSets = 1000;
constexpr long long kMaxCycles = 1000000;
constexpr double kMinTolerance = 1e-9;  // m
constexpr double kMinSpeed = 1e-6, kMaxSpeed = 100;        // m/s
constexpr double kMinDuration = 1e-3, kMaxDuration = 1e4;  // s

struct Scenario {
  std::string name;
  std::string source = "scenario";  // where it was read from, for messages
  std::string start_posture;  // empty: the robot's
  std::vector<Vec3> targets;
  std::vector<std::vector<std::string>> failure_sets;
  EpisodeOptions episode;
  SpeedProfile speed;  // of every episode; shape none: no speed control
};

// A speed profile object (the "speed" key above).
SpeedProfile read_speed_profile(const Json& json, const std::string& where);
Json speed_profile_json(const SpeedProfile& profile);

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
