// Scenarios: the episodes a set of gains is judged on.
//
// JSON: {"name": text, "start_posture": name (default: the robot's), "targets": [[x, y, z], ...],
//        "tasks": [task, ...], "failure_sets": [["JOINT", ...], ...], "max_cycles": N, "tolerance": m,
//        "speed": speed profile, "obstacles": [shape, ...]}
// A task is what fitness/task_file.hpp reads (waypoints or a curve, a switching radius, a speed
// profile); a target is the one-waypoint task. Every target and task is run once with every
// agent working, and once more per failure set. The scenario's "speed" (read as a task's, see
// task_file.hpp and core/speed.hpp) is that of every target, and of every task that gives none.
// The scenario's "obstacles" (shape_json.hpp, world frame) are in every episode, besides a task's own.
// Ranges: 1 to 10000 targets and tasks together, each coordinate within +-1000 m (kMaxLength),
// at most 1000000 waypoints in all tasks; at most 1000 failure sets; max_cycles 1 to 1000000;
// tolerance 1e-9 to 1000 m.
// The same ranges hold for reach's --target, --max-cycles, --tolerance, --speed and --duration.
//
// Robust training (fitness/sampler.hpp): "sample": {"targets": N, "failures": {"count": [a, b],
// "pool": [joint names]}, "resample": "generation" | "never", "box": [[x, y, z], [x, y, z]]} adds N
// sampled targets to the fixed ones (which may then be none), each run with a failure set of a to
// b joints from the pool (default: every joint outside the held legs); "generation" draws them
// anew every generation from (run seed, generation), "never" once from the run seed; the box
// (default the test grid's, x 0.15..0.45, y -0.45..0.05, z 0.05..1 m) bounds the hand points.
// "heldout": a scenario file (relative to this one) whose episodes, with "heldout_targets" (default
// N) targets of a sampler stream no generation draws, judge the champion at the end of a run.
// Ranges: N and heldout_targets 1 to 10000; 0 <= a <= b <= 1000 (and b at most the pool's size); the box within
// +-1000 m, low below high.
#pragma once

#include <jointly/core/episode.hpp>
#include <jointly/core/task.hpp>
#include <jointly/robots/json_input.hpp>
#include <jointly/robots/robot.hpp>

#include <string>
#include <vector>

namespace jointly {

constexpr std::size_t kMaxTargets = 10000;  // targets and tasks together
constexpr std::size_t kMaxScenarioWaypoints = 1000000;
constexpr std::size_t kMaxFailureSets = 1000;
constexpr long long kMaxCycles = 1000000;
constexpr double kMinTolerance = 1e-9;  // m

struct SampleSpec {
  int targets = 0;  // 0: no sampled episodes
  int heldout_targets = 0;  // in the held-out judge
  int failures_min = 0, failures_max = 0;
  std::vector<std::string> pool;  // empty: every joint outside the held legs
  bool per_generation = true;
  Vec3 low{0.15, -0.45, 0.05}, high{0.45, 0.05, 1.0};
};

struct Scenario {
  std::string name;
  std::string source = "scenario";  // where it was read from, for messages
  std::string start_posture;  // empty: the robot's
  std::vector<Vec3> targets;
  std::vector<Task> tasks;
  std::vector<std::vector<std::string>> failure_sets;
  EpisodeOptions episode;
  SpeedProfile speed;  // of the targets and of the tasks without their own; shape none: no speed control
  std::vector<Shape> obstacles;  // in every episode
  SampleSpec sample;
  std::string heldout;  // a scenario file; empty: none
};

Scenario read_scenario(const Json& json, const std::string& where);
Scenario load_scenario(const std::string& path);
Json scenario_json(const Scenario& scenario);

// One episode of a scenario: a task (a target is a point task) and the agents that are failed in it.
struct EpisodeSpec {
  Task task;
  std::vector<int> failed;
};

// The episodes of a scenario on a robot, per failure set (none first) its targets then its tasks;
// unknown joints in failure sets are an InputError.
std::vector<EpisodeSpec> scenario_episodes(const Robot& robot, const Scenario& scenario);

}  // namespace jointly
